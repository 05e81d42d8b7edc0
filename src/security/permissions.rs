//! A DDS Security permissions document (DDS Security 1.1 §9.4.1.3), read and evaluated as
//! RustDDS's builtin access control does (`domain_participant_permissions_document.rs`): the
//! first grant whose subject name and validity match; in it the first rule (allow or deny, in
//! document order) whose domains hold the domain and one of whose publish/subscribe criteria
//! has a topic expression matching (`glob`, as RustDDS) decides; else the grant's default.
//! Partitions and data tags are ignored (ROS 2 uses neither; RustDDS ignores them too).

use chrono::{DateTime, NaiveDateTime, Utc};
use glob::Pattern;

use super::xml::Element;

/// Publish or subscribe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Create a writer.
    Publish,
    /// Create a reader.
    Subscribe,
}

impl Action {
    /// `publish` / `subscribe`.
    pub fn as_str(self) -> &'static str {
        match self {
            Action::Publish => "publish",
            Action::Subscribe => "subscribe",
        }
    }
}

/// One rule: its verdict, domains and topic expressions per action.
#[derive(Debug, Clone)]
struct Rule {
    allow: bool,
    domains: Vec<(u16, u16)>,
    publish: Vec<Pattern>,
    subscribe: Vec<Pattern>,
}

/// One grant.
#[derive(Debug, Clone)]
pub struct Grant {
    /// `name` attribute.
    pub name: String,
    /// `subject_name` as written.
    pub subject_name: String,
    /// `not_before`.
    pub not_before: DateTime<Utc>,
    /// `not_after`.
    pub not_after: DateTime<Utc>,
    rules: Vec<Rule>,
    default_allow: bool,
}

/// The parsed document.
#[derive(Debug, Clone)]
pub struct Permissions {
    /// Grants in document order.
    pub grants: Vec<Grant>,
}

/// The XSD `dateTime` forms RustDDS accepts: RFC 3339, or without offset (then UTC, as SROS2
/// writes them).
pub fn parse_time(s: &str) -> Result<DateTime<Utc>, String> {
    DateTime::parse_from_rfc3339(s)
        .map(|d| d.with_timezone(&Utc))
        .or_else(|_| NaiveDateTime::parse_from_str(s, "%FT%H:%M:%S").map(|n| n.and_utc()))
        .map_err(|_| format!("date {s:?} is not YYYY-MM-DDTHH:MM:SS[Z|±hh:mm]"))
}

fn domains(el: &Element) -> Result<Vec<(u16, u16)>, String> {
    let num = |e: &Element| {
        e.text
            .parse::<u16>()
            .map_err(|_| format!("domain id {:?} is not a number", e.text))
    };
    let mut out = Vec::new();
    for c in &el.children {
        match c.name.as_str() {
            "id" => {
                let d = num(c)?;
                out.push((d, d));
            }
            "id_range" => {
                let min = c.first("min").map(num).transpose()?.unwrap_or(0);
                let max = c.first("max").map(num).transpose()?.unwrap_or(u16::MAX);
                out.push((min, max));
            }
            _ => {}
        }
    }
    Ok(out)
}

fn patterns(el: &Element) -> Result<Vec<Pattern>, String> {
    el.all("topics")
        .flat_map(|t| t.all("topic"))
        .map(|t| Pattern::new(&t.text).map_err(|e| format!("topic expression {:?}: {e}", t.text)))
        .collect()
}

impl Permissions {
    /// Parses the XML (the content of `permissions.p7s`).
    pub fn parse(xml: &str) -> Result<Self, String> {
        let root = Element::parse(xml)?;
        let perms = root
            .first("permissions")
            .ok_or("no <permissions> element")?;
        let mut grants = Vec::new();
        for g in perms.all("grant") {
            let name = g.attr("name").unwrap_or("").to_string();
            let subject_name = g
                .first("subject_name")
                .map(|s| s.text.clone())
                .ok_or_else(|| format!("grant {name:?} has no <subject_name>"))?;
            let validity = g
                .first("validity")
                .ok_or_else(|| format!("grant {name:?} has no <validity>"))?;
            let date = |tag: &str| {
                validity
                    .first(tag)
                    .ok_or_else(|| format!("grant {name:?}: no <{tag}>"))
                    .and_then(|e| parse_time(&e.text))
            };
            let (not_before, not_after) = (date("not_before")?, date("not_after")?);
            let mut rules = Vec::new();
            for r in &g.children {
                let allow = match r.name.as_str() {
                    "allow_rule" => true,
                    "deny_rule" => false,
                    _ => continue,
                };
                let d = r
                    .first("domains")
                    .ok_or_else(|| format!("grant {name:?}: a rule without <domains>"))?;
                let mut publish = Vec::new();
                for p in r.all("publish") {
                    publish.extend(patterns(p)?);
                }
                let mut subscribe = Vec::new();
                for s in r.all("subscribe") {
                    subscribe.extend(patterns(s)?);
                }
                rules.push(Rule {
                    allow,
                    domains: domains(d)?,
                    publish,
                    subscribe,
                });
            }
            let default_allow = g
                .first("default")
                .is_some_and(|d| d.text.eq_ignore_ascii_case("ALLOW"));
            grants.push(Grant {
                name,
                subject_name,
                not_before,
                not_after,
                rules,
                default_allow,
            });
        }
        Ok(Self { grants })
    }
}

impl Grant {
    /// Whether the grant lets the participant `action` on `topic` in `domain`.
    pub fn allows(&self, action: Action, domain: u16, topic: &str) -> bool {
        for r in &self.rules {
            if !r
                .domains
                .iter()
                .any(|&(lo, hi)| (lo..=hi).contains(&domain))
            {
                continue;
            }
            let exprs = match action {
                Action::Publish => &r.publish,
                Action::Subscribe => &r.subscribe,
            };
            if exprs.iter().any(|p| p.matches(topic)) {
                return r.allow;
            }
        }
        self.default_allow
    }

    /// Whether `now` is inside the grant's validity.
    pub fn valid_at(&self, now: DateTime<Utc>) -> bool {
        self.not_before <= now && now < self.not_after
    }
}

/// Parses an RFC 4514-style subject name (`CN=/a,O=x`) into (attribute, value) pairs, upper-cased
/// attribute names, values trimmed. Escaped commas (`\,`) are kept in the value.
pub fn subject_pairs(s: &str) -> Vec<(String, String)> {
    let mut parts = Vec::new();
    let mut cur = String::new();
    let mut esc = false;
    for c in s.chars() {
        if esc {
            cur.push(c);
            esc = false;
        } else if c == '\\' {
            esc = true;
        } else if c == ',' {
            parts.push(std::mem::take(&mut cur));
        } else {
            cur.push(c);
        }
    }
    parts.push(cur);
    let mut out: Vec<(String, String)> = parts
        .iter()
        .filter_map(|p| p.split_once('='))
        .map(|(k, v)| (k.trim().to_ascii_uppercase(), v.trim().to_string()))
        .collect();
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = r#"<dds><permissions><grant name="/n">
      <subject_name>CN=/n</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2030-01-01T00:00:00Z</not_after></validity>
      <deny_rule><domains><id>3</id></domains><publish><topics><topic>rt/cmd_vel</topic></topics></publish></deny_rule>
      <allow_rule><domains><id_range><min>0</min><max>5</max></id_range></domains>
        <publish><topics><topic>rt/*</topic></topics></publish>
        <subscribe><topics><topic>rt/cmd_?el</topic></topics></subscribe></allow_rule>
      <default>DENY</default></grant></permissions></dds>"#;

    #[test]
    fn rules_apply_in_order_then_the_default() {
        let p = Permissions::parse(DOC).unwrap();
        let g = &p.grants[0];
        assert!(g.allows(Action::Publish, 3, "rt/leg_force"));
        assert!(!g.allows(Action::Publish, 3, "rt/cmd_vel"), "deny first");
        assert!(g.allows(Action::Publish, 4, "rt/cmd_vel"));
        assert!(g.allows(Action::Subscribe, 0, "rt/cmd_vel"));
        assert!(!g.allows(Action::Subscribe, 0, "rt/leg_force"));
        assert!(
            !g.allows(Action::Publish, 9, "rt/leg_force"),
            "other domain"
        );
        assert!(g.valid_at(parse_time("2025-06-01T00:00:00Z").unwrap()));
        assert!(!g.valid_at(parse_time("2031-06-01T00:00:00Z").unwrap()));
    }

    #[test]
    fn subject_names_compare_by_pairs() {
        assert_eq!(subject_pairs("CN=/a, O=x"), subject_pairs("o=x,CN=/a"));
        assert_ne!(subject_pairs("CN=/a"), subject_pairs("CN=/b"));
    }
}
