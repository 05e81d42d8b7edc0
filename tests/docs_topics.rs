//! The topic tables of README.md and docs/node.md are the node's topic table,
//! `telemetry::topics::markdown_table()`, verbatim: the documented names, types, QoS and rates
//! cannot drift from the code that creates the endpoints.

use quartic_gait::telemetry::topics::markdown_table;

fn check(file: &str) {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let table = markdown_table();
    assert!(
        text.contains(&table),
        "{file} must hold the topic table exactly as the code writes it:\n\n{table}"
    );
}

#[test]
fn readme_holds_the_topic_table_verbatim() {
    check("README.md");
}

#[test]
fn node_guide_holds_the_topic_table_verbatim() {
    check("docs/node.md");
}
