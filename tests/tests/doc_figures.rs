//! No figure is stated twice with different values across README.md, CONTRIBUTING.md and docs/
//! (issue 24): the history lives in git, each document gives the current figure. A figure here
//! is a number with a unit (B, KB, MB, ms, µs, s, %, fps) and its label the three words before
//! it (`archive of about` 1.5 MB, `face blend median` 8.67 µs); the same label with another
//! value in another document is a stale copy. (Within one document, a table's rows or a range
//! may give one label several values.)

use std::collections::BTreeMap;

const UNITS: [&str; 8] = ["KB", "MB", "B", "ms", "µs", "s", "%", "fps"];

/// The figures of one line: (label, unit, value).
fn figures(line: &str) -> Vec<(String, &'static str, String)> {
    let chars: Vec<(usize, char)> = line.char_indices().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < chars.len() {
        let (at, c) = chars[k];
        let starts = c.is_ascii_digit() && (k == 0 || !chars[k - 1].1.is_alphanumeric());
        if !starts {
            k += 1;
            continue;
        }
        let mut e = k;
        while e < chars.len()
            && (chars[e].1.is_ascii_digit()
                || (matches!(chars[e].1, ',' | '.')
                    && chars.get(e + 1).is_some_and(|n| n.1.is_ascii_digit())))
        {
            e += 1;
        }
        let end = chars.get(e).map_or(line.len(), |x| x.0);
        let value = &line[at..end];
        let rest = line[end..].strip_prefix(' ').unwrap_or(&line[end..]);
        let unit = UNITS.iter().copied().find(|u| {
            rest.starts_with(u)
                && !rest[u.len()..]
                    .chars()
                    .next()
                    .is_some_and(|n| n.is_alphanumeric())
        });
        if let Some(unit) = unit {
            let before: String = line[..at]
                .chars()
                .map(|c| {
                    if c.is_alphanumeric() {
                        c.to_lowercase().next().unwrap_or(c)
                    } else {
                        ' '
                    }
                })
                .collect();
            let words: Vec<&str> = before.split_whitespace().collect();
            if words.len() >= 3 {
                out.push((words[words.len() - 3..].join(" "), unit, value.to_string()));
            }
        }
        k = e.max(k + 1);
    }
    out
}

#[test]
fn figures_are_stated_with_one_value_across_the_documents() {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let docs = signrt_tests::doc_commands::documents(&repo);
    assert!(docs.len() >= 5, "{docs:?}");
    // (label, unit) -> value -> the places it is stated
    let mut seen: BTreeMap<(String, &str), BTreeMap<String, Vec<String>>> = BTreeMap::new();
    let mut count = 0;
    for f in &docs {
        let text = std::fs::read_to_string(f).unwrap();
        let name = f.strip_prefix(&repo).unwrap_or(f).display().to_string();
        for (n, line) in text.lines().enumerate() {
            for (label, unit, value) in figures(line) {
                count += 1;
                seen.entry((label, unit))
                    .or_default()
                    .entry(value)
                    .or_default()
                    .push(format!("{name}:{}", n + 1));
            }
        }
    }
    let mut stale = Vec::new();
    for ((label, unit), values) in &seen {
        let files = |places: &Vec<String>| -> Vec<String> {
            places
                .iter()
                .map(|p| p.split(':').next().unwrap_or("").to_string())
                .collect()
        };
        let all: Vec<String> = values.values().flat_map(files).collect();
        let one_file = all.iter().all(|f| *f == all[0]);
        if values.len() > 1 && !one_file {
            stale.push(format!("\"{label}\" … {unit}: {values:?}"));
        }
    }
    println!("{count} figures in {} documents", docs.len());
    assert!(count > 100, "only {count} figures found");
    assert!(
        stale.is_empty(),
        "figures stated with different values:\n{}",
        stale.join("\n")
    );
}

#[test]
fn figures_are_read_with_their_labels() {
    let f = figures(
        "The archive is 1,484,530 B, built in 67 s; open 1.9 ms (p95 2.1 ms), 98.9 % agree.",
    );
    let got: Vec<(&str, &str, &str)> = f
        .iter()
        .map(|(l, u, v)| (l.as_str(), *u, v.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            ("the archive is", "B", "1,484,530"),
            ("b built in", "s", "67"),
            ("67 s open", "ms", "1.9"),
            ("9 ms p95", "ms", "2.1"),
            ("2 1 ms", "%", "98.9"),
        ]
    );
    // A number that is part of a word or has no unit is no figure.
    assert!(figures("x2 s, p95 and 42 words, 3 seconds").is_empty());
}
