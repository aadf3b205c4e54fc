//! The README's field table is the field table: the same rows the editor's
//! panels, validation and the grammar fuzz read. `PHONGMIX_BLESS=1`
//! rewrites the README's copy after a change to the table.

use phongmix::scene::field_docs::markdown_table;

const START: &str = "<!-- field table: printed by `field_docs::markdown_table` -->\n";
const END: &str = "<!-- end of field table -->";

#[test]
fn the_readme_lists_every_field_as_the_table_declares_it() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let readme = std::fs::read_to_string(&path).expect("README.md reads");
    let start = readme.find(START).expect("the README has the field table's start marker") + START.len();
    let end = start + readme[start..].find(END).expect("the README has the field table's end marker");
    let table = markdown_table();
    if std::env::var_os("PHONGMIX_BLESS").is_some() {
        std::fs::write(&path, format!("{}{table}{}", &readme[..start], &readme[end..])).expect("README.md writes");
        return;
    }
    assert!(
        readme[start..end] == table,
        "README.md's field table differs from the field table; run with PHONGMIX_BLESS=1 to rewrite it:\n{table}"
    );
}
