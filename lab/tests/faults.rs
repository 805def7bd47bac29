//! The `faults` command as a user meets it: a table, then the totals on its last line.

use std::process::Command;

#[test]
fn a_slice_of_the_campaign_prints_its_rows_and_the_totals_last() {
    let o = Command::new(env!("CARGO_BIN_EXE_lab"))
        .args([
            "faults",
            "--runs",
            "15",
            "--transport",
            "serial,can",
            "--fault",
            "drop",
        ])
        .args(["--p", "0.2", "--seed", "3"])
        .output()
        .expect("the binary runs");
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    let rows: Vec<&&str> = lines
        .iter()
        .filter(|l| l.starts_with("serial ") || l.starts_with("can "))
        .collect();
    assert_eq!(rows.len(), 2, "{out}");
    assert!(
        rows.iter()
            .all(|r| r.contains(" drop ") && r.contains("20%")),
        "{out}"
    );
    let last = lines.last().copied().unwrap_or_default();
    let numbers: Vec<u32> = last
        .strip_prefix("faults: ")
        .unwrap_or_else(|| panic!("{last}"))
        .split(", ")
        .map(|f| {
            f.rsplit(' ')
                .next()
                .and_then(|n| n.parse().ok())
                .expect("a count")
        })
        .collect();
    let names: Vec<&str> = last["faults: ".len()..]
        .split(", ")
        .map(|f| f.rsplit_once(' ').map_or("", |(n, _)| n))
        .collect();
    assert_eq!(
        names,
        [
            "runs",
            "same",
            "reported",
            "silent-wrong",
            "lost",
            "doubled",
            "hangs",
            "panics",
            "forged"
        ]
    );
    assert_eq!(numbers[0], 30);
    // The line before the last counts the retimed runs, which the last leaves out.
    let before = lines[lines.len() - 2];
    let retimed: u32 = before
        .strip_prefix("retimed ")
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{before}"));
    // same, reported, silent-wrong, hangs, panics and the retimed: lost and doubled are
    // counted beside them.
    assert_eq!(
        [1, 2, 3, 6, 7].map(|k| numbers[k]).iter().sum::<u32>() + retimed,
        30,
        "the verdicts share the runs out"
    );
}

#[test]
fn an_unknown_fault_is_a_usage_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_lab"))
        .args(["faults", "--fault", "drip"])
        .output()
        .expect("the binary runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
}
