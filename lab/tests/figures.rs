//! `docs/figures.md` and the README's quoted figures are what the code gives now.

#[test]
fn the_figures_file_and_the_readme_agree_with_the_code() {
    let drift = lab::figures_file::drift();
    assert!(
        drift.is_empty(),
        "{}\nrun `cargo run -p lab -- figures` to write them again",
        drift.join("\n")
    );
}
