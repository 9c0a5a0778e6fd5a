//! The documentation against the repository it describes: README.md stays a front page
//! (≤ 300 lines) that links every page of docs/, every relative link and anchor resolves, no
//! page points outside the repository, and every `grainkit` command shown in a shell block
//! names subcommands and options that the command line has (each subcommand's `--help`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every page of docs/, as (path relative to the root, text).
fn pages() -> Vec<(PathBuf, String)> {
    let mut out = vec![(PathBuf::from("README.md"), read(&root().join("README.md")))];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    for p in docs {
        let rel = p.strip_prefix(root()).unwrap().to_path_buf();
        out.push((rel, read(&p)));
    }
    out
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// GitHub's anchor for a heading: lower case, punctuation dropped, spaces as hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The text outside fenced code blocks, line by line.
fn prose(text: &str) -> Vec<&str> {
    let mut fenced = false;
    text.lines()
        .filter(|l| {
            if l.starts_with("```") {
                fenced = !fenced;
                return false;
            }
            !fenced
        })
        .collect()
}

fn anchors(text: &str) -> Vec<String> {
    prose(text)
        .into_iter()
        .filter(|l| l.starts_with('#'))
        .map(|l| slug(l.trim_start_matches('#')))
        .collect()
}

/// Every `[text](target)` link of the prose.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in prose(text) {
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let tail = &rest[i + 2..];
            let Some(j) = tail.find(')') else { break };
            out.push(tail[..j].to_string());
            rest = &tail[j..];
        }
    }
    out
}

#[test]
fn the_readme_is_a_front_page_that_links_every_page() {
    let readme = read(&root().join("README.md"));
    let lines = readme.lines().count();
    assert!(lines <= 300, "README.md has {lines} lines (at most 300)");
    let linked = links(&readme);
    for (path, _) in pages().iter().skip(1) {
        let target = path.to_str().unwrap();
        assert!(
            linked.iter().any(|l| l.split('#').next() == Some(target)),
            "README.md does not link {target}"
        );
    }
}

#[test]
fn every_link_and_anchor_between_the_pages_resolves() {
    let pages = pages();
    let by_path: BTreeMap<PathBuf, &String> = pages.iter().map(|(p, t)| (p.clone(), t)).collect();
    let mut checked = 0;
    for (path, text) in &pages {
        let dir = path.parent().unwrap();
        for link in links(text) {
            if link.starts_with("http://") || link.starts_with("https://") {
                continue;
            }
            let (file, anchor) = match link.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (link.as_str(), None),
            };
            let target = if file.is_empty() {
                path.clone()
            } else {
                normalize(&dir.join(file))
            };
            assert!(
                root().join(&target).exists(),
                "{}: link to {link}: {} does not exist",
                path.display(),
                target.display()
            );
            if let Some(a) = anchor {
                let text = by_path
                    .get(&target)
                    .unwrap_or_else(|| panic!("{}: anchor into {link}", path.display()));
                assert!(
                    anchors(text).iter().any(|h| h == a),
                    "{}: link {link}: no heading with anchor #{a} in {}",
                    path.display(),
                    target.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} links checked");
}

fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => {
                assert!(out.pop(), "{} leaves the repository", p.display());
            }
            std::path::Component::CurDir => {}
            c => out.push(c),
        }
    }
    out
}

/// Whether `text` names one of the papers by its place in the brief ("seed 000", "Seed
/// 001", also across a line break and a comment marker) instead of by its authors or title.
fn names_a_seed(text: &str) -> Option<usize> {
    let lower = text.to_lowercase();
    let bytes = lower.as_bytes();
    let mut from = 0;
    while let Some(i) = lower[from..].find("seed") {
        let start = from + i;
        let mut j = start + 4;
        while j < bytes.len() && matches!(bytes[j], b' ' | b'\n' | b'/' | b'!' | b'*' | b'#') {
            j += 1;
        }
        if j > start + 4 && (lower[j..].starts_with("000") || lower[j..].starts_with("001")) {
            return Some(lower[..start].matches('\n').count() + 1);
        }
        from = start + 4;
    }
    None
}

/// The line of the first "issue N" (or "Issue #N") in `text`.
fn names_an_issue(text: &str) -> Option<usize> {
    let lower = text.to_lowercase();
    let mut from = 0;
    while let Some(i) = lower[from..].find("issue ") {
        let start = from + i;
        let rest = lower[start + 6..].trim_start_matches('#');
        if rest.starts_with(|c: char| c.is_ascii_digit()) {
            return Some(lower[..start].matches('\n').count() + 1);
        }
        from = start + 6;
    }
    None
}

#[test]
fn no_page_points_outside_the_repository() {
    for (path, text) in pages() {
        for needle in ["../shared", "/work/"] {
            assert!(
                !text.contains(needle),
                "{} names {needle:?}, which a reader of the repository cannot open",
                path.display()
            );
        }
        assert_eq!(names_a_seed(&text), None, "{} cites a seed", path.display());
        assert_eq!(
            names_an_issue(&text),
            None,
            "{} names an issue",
            path.display()
        );
    }
    assert_eq!(names_a_seed("as in seed\n//! 000's cell"), Some(1));
    assert_eq!(names_a_seed("seed 7, 000 grains"), None);
    assert_eq!(names_an_issue("a\n// as before issue 19"), Some(2));
    assert_eq!(names_an_issue("a known issue with 3 grains"), None);
}

#[test]
fn the_code_cites_papers_not_seeds() {
    let mut checked = 0;
    for dir in [
        "src", "tests", "benches", "bindings", "include", "scripts", "fuzz",
    ] {
        let mut stack = vec![root().join(dir)];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                let rel = p.strip_prefix(root()).unwrap();
                if rel.starts_with("tests/data") || rel.starts_with("tests/cpp/build") {
                    continue;
                }
                if p.is_dir() {
                    if !p.ends_with("target") && !p.ends_with("corpus") {
                        stack.push(p);
                    }
                    continue;
                }
                let Ok(text) = std::fs::read_to_string(&p) else {
                    continue;
                };
                if rel == Path::new("tests/docs.rs") {
                    continue;
                }
                if let Some(line) = names_a_seed(&text) {
                    panic!("{}:{line} cites a seed instead of the paper", rel.display());
                }
                if let Some(line) = names_an_issue(&text) {
                    panic!(
                        "{}:{line} names an issue number (history goes in git)",
                        rel.display()
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} files read");
}

/// `grainkit` command lines of the shell blocks (`cargo run --release --` read as
/// `grainkit`), without their comments.
fn commands(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut shell = false;
    let mut fenced = false;
    for line in text.lines() {
        if let Some(lang) = line.strip_prefix("```") {
            fenced = !fenced;
            shell = fenced && (lang.trim() == "sh" || lang.trim() == "bash");
            continue;
        }
        if !shell {
            continue;
        }
        let code = line.split(" #").next().unwrap();
        // Each command of a list (`a && b`, `a; b`, `a | b`) on its own.
        for code in code.split(['&', ';', '|']).map(str::trim) {
            let code = code
                .strip_prefix("cargo run --release -- ")
                .map(|c| format!("grainkit {c}"))
                .unwrap_or_else(|| code.to_string());
            if let Some(args) = code.strip_prefix("grainkit ") {
                out.push(args.split_whitespace().map(str::to_string).collect());
            }
        }
    }
    out
}

/// The subcommand names listed under "Commands:" in a help text.
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

fn help(path: &[String]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_grainkit"))
        .args(path)
        .arg("--help")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "grainkit {} --help failed",
        path.join(" ")
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn every_command_in_the_docs_names_real_subcommands_and_options() {
    let mut helps: BTreeMap<Vec<String>, String> = BTreeMap::new();
    let mut checked = 0;
    for (page, text) in pages() {
        for args in commands(&text) {
            let mut path: Vec<String> = Vec::new();
            let mut h = helps.entry(vec![]).or_insert_with(|| help(&[])).clone();
            for a in &args {
                if !subcommands(&h).contains(a) {
                    break;
                }
                path.push(a.clone());
                h = helps
                    .entry(path.clone())
                    .or_insert_with(|| help(&path))
                    .clone();
            }
            assert!(
                !path.is_empty() && subcommands(&h).is_empty(),
                "{}: `grainkit {}` does not name a command (got to `{}`)",
                page.display(),
                args.join(" "),
                path.join(" ")
            );
            for a in args.iter().filter(|a| a.starts_with("--")) {
                let flag = a.split('=').next().unwrap();
                assert!(
                    h.contains(&format!("{flag} "))
                        || h.contains(&format!("{flag},"))
                        || h.lines().any(|l| l.trim_end().ends_with(flag)),
                    "{}: `grainkit {}`: {flag} is not an option of `grainkit {}`",
                    page.display(),
                    args.join(" "),
                    path.join(" ")
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} commands checked");
}
