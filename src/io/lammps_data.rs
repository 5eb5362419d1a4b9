//! Reading a LAMMPS data file (`atom_style bond`) as the sites of one body.

use std::path::Path;

use crate::build::{Shape, Sites};
use crate::error::Error;
use crate::scene::Scene;

/// Read a LAMMPS data file written for `atom_style bond` (header counts, a box,
/// `Masses`, `Atoms # bond`, `Velocities`, `Bonds`) as the sites of one body: positions
/// and velocities as given, bonds in file order with the first-named atom as owner, atoms
/// in id order (ids must be 1..N). Every particle's mass must equal `mass` (the model is
/// mono-disperse). Any other section or atom style is refused, naming it.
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
    let err = |line: usize, msg: String| Error::Input(format!("{origin}:{line}: {msg}"));
    let lines: Vec<&str> = text.lines().collect();
    let strip = |l: &str| l.split('#').next().unwrap_or("").trim().to_string();
    let (mut atoms, mut bonds, mut bond_types) = (None::<usize>, 0usize, 0usize);
    // Header: every non-blank line after the title, up to the first section keyword.
    let mut k = 1;
    while k < lines.len() {
        let l = strip(lines[k]);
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
                .map_err(|_| err(k, format!("'{}' is not a whole number", words[0])))
        };
        match &words[1..] {
            ["atoms"] => atoms = Some(count()?),
            ["bonds"] => bonds = count()?,
            ["atom", "types"] => {
                count()?;
            }
            ["bond", "types"] => bond_types = count()?,
            [_, "xlo", "xhi"] | [_, "ylo", "yhi"] | [_, "zlo", "zhi"] => {}
            ["angles"] | ["dihedrals"] | ["impropers"] => {
                if count()? > 0 {
                    return Err(err(
                        k,
                        format!("the file has {l}; hvi-dem bodies have only bonds (atom_style bond)"),
                    ));
                }
            }
            _ => {
                return Err(err(
                    k,
                    format!("header line '{l}' is not supported (give atoms, bonds, atom types, bond types and the box)"),
                ))
            }
        }
    }
    let n =
        atoms.ok_or_else(|| Error::Input(format!("{origin}: the header has no 'N atoms' line")))?;
    // Every atom and bond needs a row: counts beyond the file's lines are refused before
    // anything is allocated for them.
    for (count, what) in [(n, "atoms"), (bonds, "bonds")] {
        if count > lines.len() {
            return Err(Error::Input(format!(
                "{origin}: the header says {count} {what}, but the file has only {} lines; correct the count",
                lines.len()
            )));
        }
    }
    if bond_types > 1 {
        return Err(Error::Input(format!(
            "{origin}: {bond_types} bond types; hvi-dem has one bond term, give 1 bond type"
        )));
    }
    let mut pos: Vec<Option<[f64; 3]>> = vec![None; n];
    let mut vel: Vec<Option<[f64; 3]>> = vec![None; n];
    let mut types_mass: Vec<(usize, f64)> = Vec::new();
    let mut bond_list: Vec<[u32; 2]> = Vec::with_capacity(bonds);
    let mut seen = std::collections::HashSet::new();
    while k < lines.len() {
        let raw = lines[k];
        let head = strip(raw);
        k += 1;
        if head.is_empty() {
            continue;
        }
        let style = raw.split_once('#').map(|(_, c)| c.trim());
        let (name, rows) = match head.as_str() {
            "Masses" => ("Masses", None),
            "Atoms" => {
                if let Some(st) = style {
                    if !st.is_empty() && st != "bond" {
                        return Err(err(
                            k,
                            format!("Atoms section of style '{st}': only atom_style bond is supported (id mol type x y z)"),
                        ));
                    }
                }
                ("Atoms", Some(n))
            }
            "Velocities" => ("Velocities", Some(n)),
            "Bonds" => ("Bonds", Some(bonds)),
            other => {
                return Err(err(
                    k,
                    format!("section '{other}' is not supported (hvi-dem reads Masses, Atoms # bond, Velocities, Bonds)"),
                ))
            }
        };
        if !seen.insert(name) {
            return Err(err(k, format!("second '{name}' section")));
        }
        // Skip the blank line(s) after the keyword, then read rows until a blank line.
        while k < lines.len() && strip(lines[k]).is_empty() {
            k += 1;
        }
        let mut count = 0;
        while k < lines.len() {
            let l = strip(lines[k]);
            if l.is_empty() {
                break;
            }
            k += 1;
            count += 1;
            let f: Vec<&str> = l.split_whitespace().collect();
            let num = |s: &str| -> Result<f64, Error> {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| err(k, format!("'{s}' is not a finite number")))
            };
            let id = |s: &str, what: &str| -> Result<usize, Error> {
                match s.parse::<usize>() {
                    Ok(v) if (1..=n).contains(&v) => Ok(v - 1),
                    _ => Err(err(k, format!("{what} '{s}' is not an atom id in 1..{n}"))),
                }
            };
            let want = |c: usize, form: &str| -> Result<(), Error> {
                if f.len() == c || (name == "Atoms" && f.len() == c + 3) {
                    Ok(())
                } else {
                    Err(err(
                        k,
                        format!("{name} row has {} columns; expected '{form}'", f.len()),
                    ))
                }
            };
            match name {
                "Masses" => {
                    want(2, "type mass")?;
                    types_mass.push((k, num(f[1])?));
                }
                "Atoms" => {
                    want(6, "id mol type x y z")?;
                    let i = id(f[0], "atom id")?;
                    if pos[i].is_some() {
                        return Err(err(k, format!("atom id {} listed twice", i + 1)));
                    }
                    pos[i] = Some([num(f[3])?, num(f[4])?, num(f[5])?]);
                }
                "Velocities" => {
                    want(4, "id vx vy vz")?;
                    let i = id(f[0], "atom id")?;
                    vel[i] = Some([num(f[1])?, num(f[2])?, num(f[3])?]);
                }
                _ => {
                    want(4, "id type atom1 atom2")?;
                    let (i, j) = (id(f[2], "atom1")?, id(f[3], "atom2")?);
                    if i == j {
                        return Err(err(k, format!("bond joins atom {} to itself", i + 1)));
                    }
                    bond_list.push([i as u32, j as u32]);
                }
            }
        }
        if let Some(expect) = rows {
            if count != expect {
                return Err(err(
                    k,
                    format!("{name} section has {count} rows, the header says {expect}"),
                ));
            }
        }
    }
    for (line, m) in &types_mass {
        if *m != mass {
            return Err(err(
                *line,
                format!("mass {m} differs from material.mass = {mass}; the model is mono-disperse: set material.mass or the Masses"),
            ));
        }
    }
    for section in ["Atoms", "Velocities"] {
        if !seen.contains(section) {
            return Err(Error::Input(format!(
                "{origin}: no {section} section; hvi-dem needs explicit positions and velocities"
            )));
        }
    }
    if bonds > 0 && !seen.contains("Bonds") {
        return Err(Error::Input(format!(
            "{origin}: the header says {bonds} bonds but there is no Bonds section"
        )));
    }
    let missing = |v: &[Option<[f64; 3]>], what: &str| -> Result<Vec<[f64; 3]>, Error> {
        v.iter()
            .enumerate()
            .map(|(i, p)| {
                p.ok_or_else(|| Error::Input(format!("{origin}: atom id {} has no {what}", i + 1)))
            })
            .collect()
    };
    Ok(Sites {
        offsets: missing(&pos, "Atoms row")?,
        velocities: Some(missing(&vel, "Velocities row")?),
        bonds: bond_list,
    })
}

/// Read the data file of every `lammps_data` body of `scene` (paths relative to `base`,
/// stored back made absolute so the scene can be re-read from anywhere).
pub fn load_data_bodies(scene: &mut Scene, base: &Path) -> Result<(), Error> {
    let mass = scene.material.mass;
    for (k, body) in scene.bodies.iter_mut().enumerate() {
        if let Shape::LammpsData { file, loaded } = &mut body.shape {
            let path = if file.is_relative() {
                base.join(&*file)
            } else {
                file.clone()
            };
            let sites = read_data(&path, mass)
                .map_err(|e| Error::field(format!("body[{k}].shape.file"), e))?;
            *file = std::fs::canonicalize(&path).unwrap_or(path);
            *loaded = Some(sites);
        }
    }
    Ok(())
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
}
