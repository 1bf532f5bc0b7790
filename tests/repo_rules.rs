//! Rules the repository keeps (issue 14): no test reads the wall clock, release builds carry no
//! debug info, nothing points outside the repository, every relative link resolves, the install
//! command is reproducible (`--locked`), and every subcommand is documented.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Files below `dir` (recursively) whose name ends in `ext`, skipping target/ and hidden folders.
fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            if name != "target" && !name.starts_with('.') {
                files(&path, ext, out);
            }
        } else if name.ends_with(ext) {
            out.push(path);
        }
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// The test sources: tests/ and crates/*/tests/.
fn test_sources() -> Vec<PathBuf> {
    let mut out = Vec::new();
    files(&root().join("tests"), ".rs", &mut out);
    for entry in std::fs::read_dir(root().join("crates")).unwrap() {
        let tests = entry.unwrap().path().join("tests");
        if tests.is_dir() {
            files(&tests, ".rs", &mut out);
        }
    }
    out
}

#[test]
fn no_test_reads_the_wall_clock() {
    let sources = test_sources();
    assert!(
        sources.len() > 10,
        "found only {} test files",
        sources.len()
    );
    // Spelled in pieces so that this file does not match itself.
    let clocks = [
        ["Instant", "::now"],
        ["SystemTime", "::now"],
        [".elapsed", "()"],
    ];
    for path in sources {
        let text = read(&path);
        for [a, b] in clocks {
            let needle = format!("{a}{b}");
            assert!(
                !text.contains(&needle),
                "{} reads the clock ({needle}); timings belong in benchmarks",
                path.display()
            );
        }
    }
}

#[test]
fn release_builds_carry_no_debug_info() {
    let manifest = read(&root().join("Cargo.toml"));
    let release: String = manifest
        .split("[profile.release]")
        .nth(1)
        .map(|rest| rest.split("\n[").next().unwrap_or("").to_string())
        .unwrap_or_default();
    assert!(
        !release.contains("debug"),
        "[profile.release] sets debug: {release}"
    );
    assert!(
        !manifest.contains("[profile.bench]\ndebug"),
        "bench profile sets debug"
    );
}

/// README.md and docs/*.md.
fn documents() -> Vec<PathBuf> {
    let mut out = vec![root().join("README.md")];
    files(&root().join("docs"), ".md", &mut out);
    out
}

#[test]
fn nothing_points_outside_the_repository() {
    let mut checked = documents();
    for dir in ["crates", "tests", ".ci"] {
        files(&root().join(dir), "", &mut checked);
    }
    let outside = [
        ["../", "shared"],
        ["MODEL", ".md"],
        ["/wo", "rk/"],
        ["/ho", "me/"],
        ["/ro", "ot/"],
    ];
    for path in checked {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        for [a, b] in outside {
            let needle = format!("{a}{b}");
            for (k, line) in text.lines().enumerate() {
                // docs/model.md is ours; the upper-case name alone is the outside file.
                let hit = line.replace("docs/model.md", "").replace("model.md", "");
                assert!(
                    !hit.contains(&needle),
                    "{}:{}: `{needle}` points outside the repository: {line}",
                    path.display(),
                    k + 1
                );
            }
        }
    }
}

#[test]
fn every_relative_link_resolves() {
    let mut links = 0;
    for doc in documents() {
        let text = read(&doc);
        let dir = doc.parent().unwrap();
        for (k, line) in text.lines().enumerate() {
            let mut rest = line;
            while let Some(at) = rest.find("](") {
                let tail = &rest[at + 2..];
                let Some(end) = tail.find(')') else { break };
                let target = &tail[..end];
                rest = &tail[end..];
                if target.contains("://")
                    || target.starts_with('#')
                    || target.starts_with("mailto:")
                {
                    continue;
                }
                let file = target.split('#').next().unwrap();
                links += 1;
                assert!(
                    dir.join(file).exists(),
                    "{}:{}: link to {target} does not resolve",
                    doc.display(),
                    k + 1
                );
            }
        }
    }
    assert!(links > 20, "found only {links} relative links");
}

#[test]
fn installs_are_locked() {
    let readme = read(&root().join("README.md"));
    let installs: Vec<&str> = readme
        .lines()
        .filter(|l| l.contains("cargo install"))
        .collect();
    assert!(!installs.is_empty());
    for line in installs {
        assert!(
            line.contains("--locked"),
            "README: `cargo install` without --locked: {line}"
        );
    }
}

#[test]
fn every_subcommand_is_documented() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_qzs-cont"))
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    let commands: Vec<&str> = help
        .split("Commands:")
        .nth(1)
        .unwrap()
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(commands.len() >= 6, "{commands:?}");
    let cli = read(&root().join("docs/cli.md"));
    let readme = read(&root().join("README.md"));
    for c in commands {
        assert!(
            cli.contains(&format!("- [`{c}`](#{c})")),
            "docs/cli.md's command list lacks `{c}`"
        );
        assert!(
            cli.contains(&format!("## `{c}`")),
            "docs/cli.md has no section `{c}`"
        );
        assert!(
            readme.contains(&format!("`qzs-cont {c}")),
            "README's command table lacks `{c}`"
        );
    }
}

#[test]
fn every_figure_the_docs_show_is_regenerated_by_the_script() {
    let script = read(&root().join("docs/figures/regenerate.sh"));
    let mut shown = 0;
    for doc in documents() {
        let text = read(&doc);
        for piece in text.split("figures/").skip(1) {
            let name: String = piece
                .chars()
                .take_while(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | '.'))
                .collect();
            let name = name.trim_end_matches('.');
            if !(name.ends_with(".png") || name.ends_with(".svg")) {
                continue;
            }
            shown += 1;
            let made = match name.strip_prefix("fig").and_then(|n| n.chars().next()) {
                // `figure N` writes figN.svg and figN.png.
                Some(n) if n.is_ascii_digit() => script.contains("for n in 2 3 4 5"),
                _ => script.contains(&format!("$out/{name}")),
            };
            assert!(
                made,
                "{}: docs/figures/{name} is not regenerated by docs/figures/regenerate.sh",
                doc.display()
            );
        }
    }
    assert!(shown >= 6, "found only {shown} figures");
}
