//! The course (docs/course/) against the code: every answer a chapter writes — a number
//! followed by `<!--ans:KEY-->` — must equal, to the digits printed, the value its
//! experiment (examples/course/lab.rs) computes now; every value an experiment computes
//! must be quoted; every chapter must show its figure, and the figure must exist.

#[path = "../examples/course/lab.rs"]
#[allow(dead_code)]
mod lab;
mod scratch;

use scratch::Scratch;
use std::collections::BTreeMap;

const TAG: &str = "<!--ans:";

/// The chapter files, in reading order (`NN-name.md`).
fn chapters() -> Vec<(usize, String, String)> {
    let dir = lab::root().join("docs/course");
    let mut v: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            let n = name.get(..2)?.parse().ok()?;
            let text = std::fs::read_to_string(dir.join(&name)).unwrap();
            Some((n, name, text))
        })
        .collect();
    v.sort();
    v
}

/// The number written just before `end` in `text`, and half a unit of its last digit.
fn number_before(text: &str) -> Option<(f64, f64)> {
    let t = text.trim_end_matches(['$', ' ']);
    let start = t
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_ascii_digit() || matches!(c, '.' | 'e' | '-' | '+' | '−'))
        .last()?
        .0;
    let s = t[start..].replace('−', "-");
    let value: f64 = s.parse().ok()?;
    let (mantissa, exp) = match s.split_once('e') {
        Some((m, e)) => (m.to_string(), e.parse::<i32>().ok()?),
        None => (s.clone(), 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    Some((value, 0.5 * 10f64.powi(exp - decimals)))
}

/// Every tagged answer of `text`: (key, value, tolerance).
fn answers(name: &str, text: &str) -> Vec<(String, f64, f64)> {
    text.match_indices(TAG)
        .map(|(at, _)| {
            let key_end = text[at..].find("-->").expect("tag closed") + at;
            let key = text[at + TAG.len()..key_end].to_string();
            let (v, tol) = number_before(&text[..at])
                .unwrap_or_else(|| panic!("{name}: no number before the tag {key}"));
            (key, v, tol)
        })
        .collect()
}

#[test]
fn number_parsing_reads_the_printed_precision() {
    assert_eq!(number_before("is 0.5598"), Some((0.5598, 0.5e-4)));
    assert_eq!(number_before("$1.2e-3$"), Some((1.2e-3, 0.5e-4)));
    assert_eq!(number_before("slope −2.69"), Some((-2.69, 0.005)));
    assert_eq!(number_before("= 402"), Some((402.0, 0.5)));
    assert_eq!(number_before("no number"), None);
}

#[test]
fn every_answer_in_the_course_is_what_the_code_computes() {
    let chapters = chapters();
    let numbers: Vec<usize> = chapters.iter().map(|c| c.0).collect();
    assert_eq!(
        numbers,
        (0..lab::CHAPTERS).collect::<Vec<_>>(),
        "one file per chapter"
    );
    let scratch = Scratch::unmade("course");
    let mut failures = vec![];
    for (n, name, text) in &chapters {
        let figure = format!("figures/ch{n:02}.png");
        assert!(text.contains(&figure), "{name} does not show {figure}");
        assert!(
            lab::root().join("docs/course").join(&figure).is_file(),
            "{figure} missing: cargo run --release --example course -- {n}"
        );
        let computed: BTreeMap<&str, f64> = lab::lab(*n, &scratch).answers.into_iter().collect();
        let written = answers(name, text);
        for key in computed.keys() {
            if !written.iter().any(|w| w.0 == *key) {
                failures.push(format!("{name}: computes {key} but never quotes it"));
            }
        }
        for (key, v, tol) in written {
            match computed.get(key.as_str()) {
                None => failures.push(format!(
                    "{name}: {key} is not computed by chapter {n}'s lab"
                )),
                Some(&c) if (c - v).abs().is_nan() || (c - v).abs() > tol * (1.0 + 1e-9) => {
                    failures.push(format!("{name}: {key} written {v}, computed {c}"))
                }
                Some(_) => {}
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
