//! The documentation cannot drift from the tool: every fenced block in README.md and docs/*.md
//! that starts with `$ qzs-cont ARGS` is run (in a scratch directory holding a copy of data/ and
//! an empty docs/figures/), and its stdout must equal the rest of the block line by line, where a
//! line `...` stands for any number of lines (for wall times and long lists).
//!
//! `QZS_BLESS_DOCS=1 cargo test --release -p qzs-cli --test docs_examples` rewrites the blocks
//! with what the commands print now (keeping the `...` elisions at the end of a block), for a
//! reviewed commit after a deliberate change of the output.

mod common;
use common::run_in;
use std::path::{Path, PathBuf};

/// The workspace root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A documented example: where it is, the command, and the expected lines.
struct Example {
    file: PathBuf,
    line: usize,
    args: Vec<String>,
    expected: Vec<String>,
}

/// The `$ qzs-cont` commands of a Markdown text: fenced blocks whose first line is one; a block
/// may hold several, each followed by what it prints.
fn examples(file: &Path, text: &str) -> Vec<Example> {
    let lines: Vec<&str> = text.lines().collect();
    let command = |l: &str| l.strip_prefix("$ qzs-cont ").map(str::to_string);
    let mut out = Vec::new();
    let mut k = 0;
    while k + 1 < lines.len() {
        if !(lines[k].trim_start().starts_with("```") && command(lines[k + 1]).is_some()) {
            k += 1;
            continue;
        }
        let end = (k + 1..lines.len())
            .find(|&j| lines[j].trim_start().starts_with("```"))
            .unwrap_or_else(|| panic!("{}:{}: unclosed block", file.display(), k + 1));
        let mut j = k + 1;
        while j < end {
            let args = command(lines[j]).expect("a segment starts with a command");
            let stop = (j + 1..end)
                .find(|&i| command(lines[i]).is_some())
                .unwrap_or(end);
            out.push(Example {
                file: file.to_path_buf(),
                line: j + 1,
                args: args.split_whitespace().map(str::to_string).collect(),
                expected: lines[j + 1..stop].iter().map(|s| s.to_string()).collect(),
            });
            j = stop;
        }
        k = end + 1;
    }
    out
}

/// Whether `actual` matches `expected`, where an expected `...` line matches any run of lines.
fn matches(expected: &[String], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first == "..." => {
            (0..=actual.len()).any(|skip| matches(rest, &actual[skip..]))
        }
        Some((first, rest)) => {
            actual
                .first()
                .is_some_and(|a| a.trim_end() == first.trim_end())
                && matches(rest, &actual[1..])
        }
    }
}

/// The documented files: README.md and docs/*.md.
fn documents() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

/// Copies the files of `from` and its subdirectories (data/models/) to `to`.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_tree(&path, &target);
        } else {
            std::fs::copy(&path, target).unwrap();
        }
    }
}

/// A scratch directory laid out like the repository for the examples' relative paths, with the
/// bad files the error examples read (`bad.json`, `bad-strut.json`).
fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("docs/figures")).unwrap();
    copy_tree(&root().join("data"), &dir.path().join("data"));
    std::fs::write(dir.path().join("bad.json"), "{ not json").unwrap();
    std::fs::write(dir.path().join("bad-strut.json"), "{\"k1\": \"stiff\"}").unwrap();
    dir
}

/// What a command shows: stdout when it succeeds, stderr (its one error line) when it fails.
fn shown(dir: &Path, args: &[&str]) -> String {
    let out = run_in(dir, args);
    let text = if out.status.success() {
        out.stdout
    } else {
        out.stderr
    };
    String::from_utf8(text).expect("utf-8 output")
}

/// Replaces the expected lines of `example` in its file by `actual`, keeping a trailing `...`.
fn bless(example: &Example, actual: &str) {
    let text = std::fs::read_to_string(&example.file).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let start = example.line;
    let end = start + example.expected.len();
    let mut new: Vec<String> = actual.lines().map(str::to_string).collect();
    if example.expected.last().is_some_and(|l| l == "...") {
        let keep = example.expected.len().saturating_sub(1).min(new.len());
        new.truncate(keep.max(1));
        new.push("...".into());
    }
    lines.splice(start..end, new);
    let mut out = lines.join("\n");
    out.push('\n');
    std::fs::write(&example.file, out).unwrap();
}

#[test]
fn every_documented_command_prints_what_the_docs_show() {
    let bless_mode = std::env::var_os("QZS_BLESS_DOCS").is_some();
    let mut all = Vec::new();
    for file in documents() {
        let text = std::fs::read_to_string(&file).unwrap();
        all.extend(examples(&file, &text));
    }
    assert!(
        all.len() >= 6,
        "found only {} documented commands",
        all.len()
    );
    // Bless from the bottom of each file up, so earlier line numbers stay valid.
    all.sort_by(|a, b| (&a.file, b.line).cmp(&(&b.file, a.line)));
    let mut failures = Vec::new();
    for example in &all {
        let dir = scratch();
        let args: Vec<&str> = example.args.iter().map(String::as_str).collect();
        let actual = shown(dir.path(), &args);
        let lines: Vec<&str> = actual.lines().collect();
        if !matches(&example.expected, &lines) {
            if bless_mode {
                bless(example, &actual);
            } else {
                failures.push(format!(
                    "{}:{}: `qzs-cont {}` prints\n{actual}",
                    example.file.display(),
                    example.line,
                    example.args.join(" ")
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} stale examples:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn elisions_match_any_run_of_lines() {
    let e = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(matches(&e(&["a", "...", "d"]), &["a", "b", "c", "d"]));
    assert!(matches(&e(&["a", "..."]), &["a"]));
    assert!(!matches(&e(&["a", "b"]), &["a", "c"]));
    assert!(!matches(&e(&["a"]), &["a", "b"]));
}
