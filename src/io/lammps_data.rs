//! Reading a LAMMPS data file (`atom_style bond`) as the sites of one body.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use crate::build::Sites;
use crate::error::Error;

/// Read a LAMMPS data file written for `atom_style bond` (header counts, a box,
/// `Masses`, `Atoms # bond`, `Velocities`, `Bonds`) as the sites of one body: positions
/// and velocities as given, bonds in file order with the first-named atom as owner, atoms
/// in id order (ids must be 1..N). Every particle's mass must equal `mass` (the model is
/// mono-disperse). Any other section or atom style is refused, naming it, and so is what
/// LAMMPS `read_data` refuses: an atom or bond type the header does not declare, an atom
/// type without a mass.
pub fn read_data(path: &Path, mass: f64) -> Result<Sites, Error> {
    let shown = path.display().to_string();
    // At most 1 GiB: a device or a runaway file (/dev/zero) must not fill memory.
    let limit: u64 = 1 << 30;
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| std::io::Read::read_to_string(&mut std::io::Read::take(f, limit + 1), &mut text))
        .map_err(|e| {
            Error::Input(format!(
                "{shown}: cannot read the LAMMPS data file: {e}; check the path (relative to the scene file)"
            ))
        })?;
    if text.len() as u64 > limit {
        return Err(Error::Input(format!(
            "{shown}: larger than {} MB; split the body or check the path",
            limit >> 20
        )));
    }
    parse_data(&text, &shown, mass)
}

/// [`read_data`] on text already read; `origin` names it in errors.
pub fn parse_data(text: &str, origin: &str, mass: f64) -> Result<Sites, Error> {
    let file = File {
        origin,
        lines: text.lines().collect(),
    };
    let (header, first_section) = file.header()?;
    file.check_counts(&header)?;
    let mut parts = Parts::new(&header);
    file.sections(first_section, &header, &mut parts)?;
    parts.finish(&file, &header, mass)
}

/// The file's lines and its name for messages.
struct File<'a> {
    origin: &'a str,
    lines: Vec<&'a str>,
}

/// The counts the header declares; `atom_types_line` is where it declares the atom types.
#[derive(Default)]
struct Header {
    atoms: usize,
    bonds: usize,
    atom_types: usize,
    atom_types_line: usize,
    bond_types: usize,
}

/// A section of the body part of the file.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Section {
    Masses,
    Atoms,
    Velocities,
    Bonds,
}

impl Section {
    fn name(self) -> &'static str {
        match self {
            Section::Masses => "Masses",
            Section::Atoms => "Atoms",
            Section::Velocities => "Velocities",
            Section::Bonds => "Bonds",
        }
    }
}

/// What the sections hold so far.
struct Parts {
    pos: Vec<Option<[f64; 3]>>,
    vel: Vec<Option<[f64; 3]>>,
    /// (line, atom type, mass) of each Masses row.
    masses: Vec<(usize, usize, f64)>,
    bonds: Vec<[u32; 2]>,
    /// Line of the first row of each bonded pair (lower id first).
    pair_lines: HashMap<(u32, u32), usize>,
    seen: HashSet<Section>,
}

/// The text before any `#` comment, trimmed.
fn strip(l: &str) -> &str {
    l.split('#').next().unwrap_or("").trim()
}

impl File<'_> {
    /// An input error at 1-based `line`: `FILE:LINE: msg`.
    fn err(&self, line: usize, msg: impl std::fmt::Display) -> Error {
        Error::Input(format!("{}:{line}: {msg}", self.origin))
    }

    /// An input error about the whole file: `FILE: msg`.
    fn whole(&self, msg: impl std::fmt::Display) -> Error {
        Error::Input(format!("{}: {msg}", self.origin))
    }

    /// The header: every non-blank line after the title, up to the first section
    /// keyword; returns it and the index of that keyword's line.
    fn header(&self) -> Result<(Header, usize), Error> {
        let mut h = Header::default();
        let mut atoms = None;
        let mut k = 1;
        while k < self.lines.len() {
            let l = strip(self.lines[k]);
            // Section keywords start with a letter, header lines with a number.
            if l.starts_with(char::is_alphabetic) {
                break;
            }
            k += 1;
            if l.is_empty() {
                continue;
            }
            let words: Vec<&str> = l.split_whitespace().collect();
            let count = || -> Result<usize, Error> {
                words[0]
                    .parse()
                    .map_err(|_| self.err(k, format!("'{}' is not a whole number", words[0])))
            };
            match &words[1..] {
                ["atoms"] => atoms = Some(count()?),
                ["bonds"] => h.bonds = count()?,
                ["atom", "types"] => (h.atom_types, h.atom_types_line) = (count()?, k),
                ["bond", "types"] => h.bond_types = count()?,
                [_, "xlo", "xhi"] | [_, "ylo", "yhi"] | [_, "zlo", "zhi"] => {}
                ["angles"] | ["dihedrals"] | ["impropers"] => {
                    if count()? > 0 {
                        return Err(self.err(
                            k,
                            format!("the file has {l}; hvi-dem bodies have only bonds (atom_style bond)"),
                        ));
                    }
                }
                _ => {
                    return Err(self.err(
                        k,
                        format!("header line '{l}' is not supported (give atoms, bonds, atom types, bond types and the box)"),
                    ))
                }
            }
        }
        h.atoms = atoms.ok_or_else(|| self.whole("the header has no 'N atoms' line"))?;
        Ok((h, k))
    }

    /// Counts the file cannot hold, or the model cannot use, refused before anything is
    /// allocated for them.
    fn check_counts(&self, h: &Header) -> Result<(), Error> {
        // Every atom and bond needs a row.
        for (count, what) in [(h.atoms, "atoms"), (h.bonds, "bonds")] {
            if count > self.lines.len() {
                return Err(self.whole(format!(
                    "the header says {count} {what}, but the file has only {} lines; correct the count",
                    self.lines.len()
                )));
            }
        }
        if h.bond_types > 1 {
            return Err(self.whole(format!(
                "{} bond types; hvi-dem has one bond term, give 1 bond type",
                h.bond_types
            )));
        }
        if h.atoms > 0 && h.atom_types == 0 {
            return Err(self.whole(
                "the header declares no atom types; give 'N atom types' (and a Masses line for each)",
            ));
        }
        Ok(())
    }

    /// The sections from line index `k` on: a keyword line, blank line(s), then rows up
    /// to a blank line.
    fn sections(&self, mut k: usize, h: &Header, parts: &mut Parts) -> Result<(), Error> {
        while k < self.lines.len() {
            let raw = self.lines[k];
            k += 1;
            if strip(raw).is_empty() {
                continue;
            }
            let section = self.keyword(raw, k)?;
            if !parts.seen.insert(section) {
                return Err(self.err(k, format!("second '{}' section", section.name())));
            }
            while k < self.lines.len() && strip(self.lines[k]).is_empty() {
                k += 1;
            }
            let mut count = 0;
            while k < self.lines.len() && !strip(self.lines[k]).is_empty() {
                k += 1;
                count += 1;
                let row = Row {
                    file: self,
                    line: k,
                    f: strip(self.lines[k - 1]).split_whitespace().collect(),
                    section,
                };
                parts.add(&row, h)?;
            }
            let expect = match section {
                Section::Masses => None,
                Section::Atoms | Section::Velocities => Some(h.atoms),
                Section::Bonds => Some(h.bonds),
            };
            if let Some(expect) = expect.filter(|&e| e != count) {
                return Err(self.err(
                    k,
                    format!(
                        "{} section has {count} rows, the header says {expect}",
                        section.name()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The section a keyword line (1-based `line`) opens.
    fn keyword(&self, raw: &str, line: usize) -> Result<Section, Error> {
        match strip(raw) {
            "Masses" => Ok(Section::Masses),
            "Atoms" => match raw.split_once('#').map(|(_, c)| c.trim()) {
                Some(st) if !st.is_empty() && st != "bond" => Err(self.err(
                    line,
                    format!("Atoms section of style '{st}': only atom_style bond is supported (id mol type x y z)"),
                )),
                _ => Ok(Section::Atoms),
            },
            "Velocities" => Ok(Section::Velocities),
            "Bonds" => Ok(Section::Bonds),
            other => Err(self.err(
                line,
                format!("section '{other}' is not supported (hvi-dem reads Masses, Atoms # bond, Velocities, Bonds)"),
            )),
        }
    }
}

/// One row of a section: its 1-based line and its whitespace-separated fields.
struct Row<'a> {
    file: &'a File<'a>,
    line: usize,
    f: Vec<&'a str>,
    section: Section,
}

impl Row<'_> {
    fn err(&self, msg: impl std::fmt::Display) -> Error {
        self.file.err(self.line, msg)
    }

    /// Refuse a row without `c` columns (Atoms rows may carry three image flags more).
    fn want(&self, c: usize, form: &str) -> Result<(), Error> {
        let n = self.f.len();
        if n == c || (self.section == Section::Atoms && n == c + 3) {
            Ok(())
        } else {
            Err(self.err(format!(
                "{} row has {n} columns; expected '{form}'",
                self.section.name()
            )))
        }
    }

    /// Column `c` as a finite number.
    fn num(&self, c: usize) -> Result<f64, Error> {
        let s = self.f[c];
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.err(format!("'{s}' is not a finite number")))
    }

    /// Columns `c..c + 3` as a vector.
    fn vector(&self, c: usize) -> Result<[f64; 3], Error> {
        Ok([self.num(c)?, self.num(c + 1)?, self.num(c + 2)?])
    }

    /// Column `c` as a 1-based atom id in 1..n, returned 0-based.
    fn id(&self, c: usize, what: &str, n: usize) -> Result<usize, Error> {
        let s = self.f[c];
        match s.parse::<usize>() {
            Ok(v) if (1..=n).contains(&v) => Ok(v - 1),
            _ => Err(self.err(format!("{what} '{s}' is not an atom id in 1..{n}"))),
        }
    }

    /// Column `c` as a type in 1..n, as declared by the header's `n {kind} types`.
    fn kind(&self, c: usize, kind: &str, n: usize) -> Result<usize, Error> {
        let s = self.f[c];
        match s.parse::<usize>() {
            Ok(v) if (1..=n).contains(&v) => Ok(v),
            _ if n == 0 => Err(self.err(format!(
                "{kind} type '{s}' is not declared: the header has no '{kind} types' line; LAMMPS refuses it (give '1 {kind} types')"
            ))),
            _ => Err(self.err(format!(
                "{kind} type '{s}' is not declared: the header says {n} {kind} types (valid 1..{n}); LAMMPS refuses it"
            ))),
        }
    }
}

impl Parts {
    fn new(h: &Header) -> Parts {
        Parts {
            pos: vec![None; h.atoms],
            vel: vec![None; h.atoms],
            masses: Vec::new(),
            bonds: Vec::with_capacity(h.bonds),
            pair_lines: HashMap::with_capacity(h.bonds),
            seen: HashSet::new(),
        }
    }

    /// Take one row of its section.
    fn add(&mut self, r: &Row, h: &Header) -> Result<(), Error> {
        let n = h.atoms;
        match r.section {
            Section::Masses => {
                r.want(2, "type mass")?;
                let t = r.kind(0, "atom", h.atom_types)?;
                self.masses.push((r.line, t, r.num(1)?));
            }
            Section::Atoms => {
                r.want(6, "id mol type x y z")?;
                let i = r.id(0, "atom id", n)?;
                r.kind(2, "atom", h.atom_types)?;
                if self.pos[i].is_some() {
                    return Err(r.err(format!("atom id {} listed twice", i + 1)));
                }
                self.pos[i] = Some(r.vector(3)?);
            }
            Section::Velocities => {
                r.want(4, "id vx vy vz")?;
                let i = r.id(0, "atom id", n)?;
                self.vel[i] = Some(r.vector(1)?);
            }
            Section::Bonds => self.add_bond(r, h)?,
        }
        Ok(())
    }

    /// A Bonds row: a declared type and two different atoms, each pair once.
    fn add_bond(&mut self, r: &Row, h: &Header) -> Result<(), Error> {
        r.want(4, "id type atom1 atom2")?;
        r.kind(1, "bond", h.bond_types)?;
        let (i, j) = (r.id(2, "atom1", h.atoms)?, r.id(3, "atom2", h.atoms)?);
        if i == j {
            return Err(r.err(format!("bond joins atom {} to itself", i + 1)));
        }
        let [i, j] = [i as u32, j as u32];
        if let Some(first) = self.pair_lines.insert((i.min(j), i.max(j)), r.line) {
            // LAMMPS stores one copy on each atom and fix bond/break deletes both in one
            // step; the engine would delete one copy per step.
            return Err(r.err(format!(
                "atoms {} and {} are bonded twice (first at line {first}): LAMMPS stores one copy on each atom and breaks both in one step, hvi-dem would break one per step; list each pair once",
                i + 1,
                j + 1
            )));
        }
        self.bonds.push([i, j]);
        Ok(())
    }

    /// Checks of the whole file, then its sites.
    fn finish(self, file: &File, h: &Header, mass: f64) -> Result<Sites, Error> {
        for &(line, _, m) in &self.masses {
            if m != mass {
                return Err(file.err(
                    line,
                    format!("mass {m} differs from material.mass = {mass}; the model is mono-disperse: set material.mass or the Masses"),
                ));
            }
        }
        let typed: HashSet<usize> = self.masses.iter().map(|m| m.1).collect();
        if let Some(t) = (1..=h.atom_types).find(|t| !typed.contains(t)) {
            return Err(file.err(
                h.atom_types_line,
                format!(
                    "{} atom types, but Masses gives no mass for type {t}; give one Masses line per type (LAMMPS refuses a type without a mass)",
                    h.atom_types
                ),
            ));
        }
        for section in [Section::Atoms, Section::Velocities] {
            if !self.seen.contains(&section) {
                return Err(file.whole(format!(
                    "no {} section; hvi-dem needs explicit positions and velocities",
                    section.name()
                )));
            }
        }
        if h.bonds > 0 && !self.seen.contains(&Section::Bonds) {
            return Err(file.whole(format!(
                "the header says {} bonds but there is no Bonds section",
                h.bonds
            )));
        }
        let all = |v: Vec<Option<[f64; 3]>>, what: &str| -> Result<Vec<[f64; 3]>, Error> {
            v.into_iter()
                .enumerate()
                .map(|(i, p)| {
                    p.ok_or_else(|| file.whole(format!("atom id {} has no {what}", i + 1)))
                })
                .collect()
        };
        Ok(Sites {
            offsets: all(self.pos, "Atoms row")?,
            velocities: Some(all(self.vel, "Velocities row")?),
            bonds: self.bonds,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DATA: &str = "title\n\n2 atoms\n1 atom types\n1 bonds\n1 bond types\n\n-5 5 xlo xhi\n-5 5 ylo yhi\n-5 5 zlo zhi\n\nMasses\n\n1 1\n\nAtoms # bond\n\n2 1 1 1.5 0 0\n1 1 1 0.25 0 0\n\nVelocities\n\n1 0.5 0 0\n2 -0.5 0 1e-3\n\nBonds\n\n1 1 2 1\n";

    #[test]
    fn data_file_reads_in_id_order_with_bond_owner_first() {
        let s = parse_data(DATA, "d", 1.0).unwrap();
        assert_eq!(s.offsets, vec![[0.25, 0.0, 0.0], [1.5, 0.0, 0.0]]);
        assert_eq!(s.velocities.unwrap()[1], [-0.5, 0.0, 1e-3]);
        assert_eq!(s.bonds, vec![[1, 0]]);
    }

    #[test]
    fn unsupported_sections_and_styles_are_named() {
        let angles =
            DATA.replace("1 bond types\n", "1 bond types\n0 angles\n") + "\nAngles\n\n1 1 1 2 1\n";
        let e = parse_data(&angles, "d", 1.0).unwrap_err().to_string();
        assert!(e.contains("section 'Angles' is not supported"), "{e}");
        let atomic = DATA.replace("Atoms # bond", "Atoms # atomic");
        let e = parse_data(&atomic, "d", 1.0).unwrap_err().to_string();
        assert!(e.contains("style 'atomic'"), "{e}");
        let e = parse_data(DATA, "d", 2.0).unwrap_err().to_string();
        assert!(e.contains("material.mass"), "{e}");
        let short = DATA.replace("\n2 -0.5 0 1e-3", "");
        let e = parse_data(&short, "d", 1.0).unwrap_err().to_string();
        assert!(e.contains("Velocities section has 1 rows"), "{e}");
    }

    /// The error of `text`, which must be refused.
    fn refusal(text: &str) -> String {
        parse_data(text, "d", 1.0).unwrap_err().to_string()
    }

    #[test]
    fn a_pair_bonded_twice_is_refused_in_either_order() {
        let three = DATA
            .replace("2 atoms", "3 atoms")
            .replace("1 bonds", "2 bonds")
            .replace("1 1 1 0.25 0 0\n", "1 1 1 0.25 0 0\n3 1 1 3 0 0\n")
            .replace("2 -0.5 0 1e-3\n", "2 -0.5 0 1e-3\n3 0 0 0\n");
        // Lines 30 and 31 are the Bonds rows.
        for (second, named) in [("2 1 2 1", "2 and 1"), ("2 1 1 2", "1 and 2")] {
            let text = three.replace("1 1 2 1\n", &format!("1 1 2 1\n{second}\n"));
            assert_eq!(
                refusal(&text),
                format!("d:31: atoms {named} are bonded twice (first at line 30): LAMMPS stores one copy on each atom and breaks both in one step, hvi-dem would break one per step; list each pair once")
            );
        }
        // Two different pairs are fine.
        let fine = three.replace("1 1 2 1\n", "1 1 2 1\n2 1 3 1\n");
        assert_eq!(
            parse_data(&fine, "d", 1.0).unwrap().bonds,
            vec![[1, 0], [2, 0]]
        );
    }

    #[test]
    fn undeclared_bond_types_are_refused() {
        assert_eq!(
            refusal(&DATA.replace("1 1 2 1\n", "1 2 2 1\n")),
            "d:28: bond type '2' is not declared: the header says 1 bond types (valid 1..1); LAMMPS refuses it"
        );
        assert_eq!(
            refusal(&DATA.replace("1 1 2 1\n", "1 0 2 1\n")),
            "d:28: bond type '0' is not declared: the header says 1 bond types (valid 1..1); LAMMPS refuses it"
        );
        assert_eq!(
            refusal(&DATA.replace("1 bond types\n", "")),
            "d:27: bond type '1' is not declared: the header has no 'bond types' line; LAMMPS refuses it (give '1 bond types')"
        );
    }

    #[test]
    fn atom_types_need_a_mass_each_and_bound_the_rows() {
        assert_eq!(
            refusal(&DATA.replace("1 atom types", "2 atom types")),
            "d:4: 2 atom types, but Masses gives no mass for type 2; give one Masses line per type (LAMMPS refuses a type without a mass)"
        );
        assert_eq!(
            refusal(&DATA.replace("\n1 1\n\nAtoms", "\n3 1\n\nAtoms")),
            "d:14: atom type '3' is not declared: the header says 1 atom types (valid 1..1); LAMMPS refuses it"
        );
        assert_eq!(
            refusal(&DATA.replace("2 1 1 1.5 0 0", "2 1 2 1.5 0 0")),
            "d:18: atom type '2' is not declared: the header says 1 atom types (valid 1..1); LAMMPS refuses it"
        );
        let no_masses = DATA.replace("Masses\n\n1 1\n\n", "");
        assert!(refusal(&no_masses)
            .starts_with("d:4: 1 atom types, but Masses gives no mass for type 1"));
        let two = DATA
            .replace("1 atom types", "2 atom types")
            .replace("\n1 1\n\nAtoms", "\n1 1\n2 1\n\nAtoms")
            .replace("2 1 1 1.5 0 0", "2 1 2 1.5 0 0");
        assert_eq!(parse_data(&two, "d", 1.0).unwrap().offsets.len(), 2);
    }
}
