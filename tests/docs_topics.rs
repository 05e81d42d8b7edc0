//! README.md's topic table is the node's topic table: `telemetry::topics::markdown_table()`,
//! verbatim, so that the documented names, types, QoS and rates cannot drift from the code.

use quartic_gait::telemetry::topics::markdown_table;

#[test]
fn readme_holds_the_topic_table_verbatim() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let table = markdown_table();
    assert!(
        readme.contains(&table),
        "README.md must hold the topic table exactly as the code writes it:\n\n{table}"
    );
}
