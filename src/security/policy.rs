//! SROS2's policy format (`policy.xsd`, version 0.2.0) and its transform into a DDS Security
//! permissions document, as SROS2's `policy/templates/dds/permissions.xsl` does it: one grant per
//! enclave `profiles` element, subject `CN=<enclave path>`, the certificate's validity, a deny
//! rule and an allow rule for the profiles' `DENY`/`ALLOW` qualifiers, an allow rule for
//! `ros_discovery_info` (SROS2 adds it for the RMWs that publish the ROS graph there, as
//! ros2-client does), `<default>DENY</default>`.
//!
//! Names are resolved as the XSL does: `/abs` as is, `~/x` under the profile's namespace and
//! node, `x` under the namespace; topics get `rt`, services `rq…Request`/`rr…Reply`, actions
//! their `_action/` topics. Within a rule the publish topics form one list and the subscribe
//! topics another, sorted by group and without duplicates (the XSL's `sort` and `prune` modes).
//! Not supported: `xi:include` in policies.

use super::xml::{Element, escape};

/// Permissions as SROS2 writes them for one policy.
#[derive(Debug, Clone, PartialEq)]
pub struct PermissionsSpec {
    /// Domain id written in every rule (`ROS_DOMAIN_ID` for `ros2 security`).
    pub domain_id: u16,
    /// `not_before` of every grant (the enclave certificate's, `YYYY-MM-DDTHH:MM:SS`, UTC).
    pub not_before: String,
    /// `not_after` of every grant.
    pub not_after: String,
}

/// Which side of a rule.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Side {
    Publish,
    Subscribe,
}

/// One rule being built: each translated profile element adds a group of topics to a side.
#[derive(Default)]
struct RuleBuild {
    publish: Vec<Vec<String>>,
    subscribe: Vec<Vec<String>>,
}

impl RuleBuild {
    fn add(&mut self, side: Side, topics: Vec<String>) {
        match side {
            Side::Publish => self.publish.push(topics),
            Side::Subscribe => self.subscribe.push(topics),
        }
    }

    fn is_empty(&self) -> bool {
        self.publish.is_empty() && self.subscribe.is_empty()
    }
}

/// The XSL's `sort` (groups by their first topic, stable) then `prune` (drop repeats).
fn merged(mut groups: Vec<Vec<String>>) -> Vec<String> {
    groups.sort_by(|a, b| a.first().cmp(&b.first()));
    let mut out: Vec<String> = Vec::new();
    for t in groups.into_iter().flatten() {
        if !out.contains(&t) {
            out.push(t);
        }
    }
    out
}

/// `DelimitNamespace`: the namespace with one trailing `/`.
fn delimit(ns: &str) -> String {
    if ns.ends_with('/') {
        ns.to_string()
    } else {
        format!("{ns}/")
    }
}

/// The fully qualified name of a `topic`/`service`/`action` in a profile.
fn resolve(profile: &Element, name: &str) -> String {
    let ns = profile.attr("ns").unwrap_or("");
    let node = profile.attr("node").unwrap_or("");
    if name.starts_with('/') {
        name.to_string()
    } else if let Some(rest) = name.strip_prefix('~') {
        format!("{}{node}{rest}", delimit(ns))
    } else {
        format!("{}{name}", delimit(ns))
    }
}

/// Adds what one profile child (`topics`, `services`, `actions`) grants under `qualifier`.
fn translate(profile: &Element, item: &Element, qualifier: &str, rule: &mut RuleBuild) {
    let names = |child: &str| -> Vec<String> {
        item.all(child).map(|e| resolve(profile, &e.text)).collect()
    };
    let has = |attr: &str| item.attr(attr) == Some(qualifier);
    let map = |v: &[String], f: &dyn Fn(&str) -> Vec<String>| -> Vec<String> {
        v.iter().flat_map(|n| f(n)).collect()
    };
    const REQ: [&str; 3] = ["cancel_goal", "get_result", "send_goal"];
    let action_req = |n: &str| -> Vec<String> {
        REQ.iter()
            .map(|s| format!("rq{n}/_action/{s}Request"))
            .collect()
    };
    let action_rep = |n: &str| -> Vec<String> {
        let mut v: Vec<String> = REQ
            .iter()
            .map(|s| format!("rr{n}/_action/{s}Reply"))
            .collect();
        v.push(format!("rt{n}/_action/feedback"));
        v.push(format!("rt{n}/_action/status"));
        v
    };
    match item.name.as_str() {
        "topics" => {
            let t = names("topic");
            let rt: Vec<String> = t.iter().map(|n| format!("rt{n}")).collect();
            if has("publish") {
                rule.add(Side::Publish, rt.clone());
            }
            if has("subscribe") {
                rule.add(Side::Subscribe, rt);
            }
        }
        "services" => {
            let s = names("service");
            let rq: Vec<String> = s.iter().map(|n| format!("rq{n}Request")).collect();
            let rr: Vec<String> = s.iter().map(|n| format!("rr{n}Reply")).collect();
            if has("request") {
                rule.add(Side::Publish, rq.clone());
                rule.add(Side::Subscribe, rr.clone());
            }
            if has("reply") {
                rule.add(Side::Publish, rr);
                rule.add(Side::Subscribe, rq);
            }
        }
        "actions" => {
            let a = names("action");
            if has("call") {
                rule.add(Side::Publish, map(&a, &action_req));
                rule.add(Side::Subscribe, map(&a, &action_rep));
            }
            if has("execute") {
                rule.add(Side::Publish, map(&a, &action_rep));
                rule.add(Side::Subscribe, map(&a, &action_req));
            }
        }
        _ => {}
    }
}

fn write_rule(out: &mut String, tag: &str, rule: RuleBuild, domain_id: u16) {
    out.push_str(&format!(
        "      <{tag}>\n        <domains>\n          <id>{domain_id}</id>\n        </domains>\n"
    ));
    for (side, groups) in [("publish", rule.publish), ("subscribe", rule.subscribe)] {
        if groups.is_empty() {
            continue;
        }
        out.push_str(&format!("        <{side}>\n          <topics>\n"));
        for t in merged(groups) {
            out.push_str(&format!("            <topic>{}</topic>\n", escape(&t)));
        }
        out.push_str(&format!("          </topics>\n        </{side}>\n"));
    }
    out.push_str(&format!("      </{tag}>\n"));
}

/// The enclave paths a policy names.
pub fn enclaves(policy: &str) -> Result<Vec<String>, String> {
    let root = Element::parse(policy)?;
    Ok(root
        .first("enclaves")
        .into_iter()
        .flat_map(|e| e.all("enclave"))
        .filter_map(|e| e.attr("path").map(str::to_string))
        .collect())
}

/// The permissions document for `enclave` of a policy (SROS2's `get_policy(identity, file)`
/// picks that one enclave), or an error if the policy is malformed or lacks the enclave.
pub fn permissions_xml(
    policy: &str,
    enclave: &str,
    spec: &PermissionsSpec,
) -> Result<String, String> {
    let root = Element::parse(policy)?;
    if root.name != "policy" {
        return Err(format!("root element <{}>, expected <policy>", root.name));
    }
    let enclave_el = root
        .first("enclaves")
        .into_iter()
        .flat_map(|e| e.all("enclave"))
        .find(|e| e.attr("path") == Some(enclave))
        .ok_or_else(|| format!("the policy has no <enclave path=\"{enclave}\">"))?;
    Ok(permissions_for(enclave_el, enclave, spec))
}

/// The permissions document for one `<enclave>` element, its grants named `name`.
pub fn permissions_for(enclave_el: &Element, name: &str, spec: &PermissionsSpec) -> String {
    let mut out = String::from(
        "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" \
         xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n  <permissions>\n",
    );
    let d = spec.domain_id;
    for profiles in enclave_el.all("profiles") {
        out.push_str(&format!("    <grant name=\"{}\">\n", escape(name)));
        out.push_str(&format!(
            "      <subject_name>CN={}</subject_name>\n      <validity>\n        <not_before>{}</not_before>\n        <not_after>{}</not_after>\n      </validity>\n",
            escape(name),
            escape(&spec.not_before),
            escape(&spec.not_after)
        ));
        for (qualifier, tag) in [("DENY", "deny_rule"), ("ALLOW", "allow_rule")] {
            let mut rule = RuleBuild::default();
            for profile in profiles.all("profile") {
                for item in &profile.children {
                    translate(profile, item, qualifier, &mut rule);
                }
            }
            if !rule.is_empty() {
                write_rule(&mut out, tag, rule, d);
            }
        }
        let mut discovery = RuleBuild::default();
        discovery.add(Side::Publish, vec!["ros_discovery_info".into()]);
        discovery.add(Side::Subscribe, vec!["ros_discovery_info".into()]);
        write_rule(&mut out, "allow_rule", discovery, d);
        out.push_str("      <default>DENY</default>\n    </grant>\n");
    }
    out.push_str("  </permissions>\n</dds>\n");
    out
}

/// SROS2's `policy/defaults/policy.xml` for one enclave: every topic, service and action
/// allowed (what `ros2 security create_enclave` grants until a policy replaces it).
pub fn default_policy(enclave: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<policy version="0.2.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <enclaves>
    <enclave path="{}">
      <profiles>
        <profile ns="/" node="default">
          <topics publish="ALLOW" subscribe="ALLOW">
            <topic>/*</topic>
          </topics>
          <services reply="ALLOW" request="ALLOW">
            <service>/*</service>
          </services>
          <actions call="ALLOW" execute="ALLOW">
            <action>/*</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
"#,
        escape(enclave)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> PermissionsSpec {
        PermissionsSpec {
            domain_id: 7,
            not_before: "2026-01-01T00:00:00".into(),
            not_after: "2036-01-01T00:00:00".into(),
        }
    }

    #[test]
    fn names_and_services_translate_as_the_xsl() {
        let policy = r#"<policy version="0.2.0"><enclaves><enclave path="/talker"><profiles>
          <profile ns="/ns" node="talker">
            <topics publish="ALLOW"><topic>chatter</topic><topic>~/private</topic></topics>
            <topics subscribe="DENY"><topic>/secret</topic></topics>
            <services reply="ALLOW"><service>~/get_parameters</service></services>
          </profile></profiles></enclave></enclaves></policy>"#;
        let x = permissions_xml(policy, "/talker", &spec()).unwrap();
        assert!(x.contains("<subject_name>CN=/talker</subject_name>"), "{x}");
        assert!(x.contains("<topic>rt/ns/chatter</topic>"), "{x}");
        assert!(x.contains("<topic>rt/ns/talker/private</topic>"), "{x}");
        assert!(x.contains("<topic>rr/ns/talker/get_parametersReply</topic>"));
        assert!(x.contains("<topic>rq/ns/talker/get_parametersRequest</topic>"));
        assert!(x.contains("<id>7</id>"));
        let deny = x.find("<deny_rule>").unwrap();
        let allow = x.find("<allow_rule>").unwrap();
        assert!(deny < allow, "deny rules come first, as in SROS2");
        assert!(x.contains("<topic>ros_discovery_info</topic>"));
        assert!(permissions_xml(policy, "/other", &spec()).is_err());
    }

    #[test]
    fn the_default_policy_allows_everything() {
        let x = permissions_xml(&default_policy("/a/b"), "/a/b", &spec()).unwrap();
        for t in [
            "rt/*",
            "rq/*Request",
            "rr/*Reply",
            "rq/*/_action/send_goalRequest",
        ] {
            assert!(x.contains(&format!("<topic>{t}</topic>")), "{t}: {x}");
        }
        assert_eq!(enclaves(&default_policy("/a/b")).unwrap(), ["/a/b"]);
    }
}
