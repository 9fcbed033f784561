//! File-name labels of the tests and controllers of a study: the test kind (`free`), or kind
//! and protocol index (`free0`, `free2`) when a kind repeats; controller names reduced to
//! letters, digits, `_` and `-` (made unique), so `free_tuned_pid.csv`.

use crate::job::{ControllerId, StudyResult};

/// Labels by test index and by controller (in first-seen order).
#[derive(Debug, Clone)]
pub struct Labels {
    /// `(test_index, kind, label)` in protocol order.
    pub tests: Vec<(usize, &'static str, String)>,
    /// `(controller, file label)` in the order of the test matrix.
    pub controllers: Vec<(ControllerId, String)>,
}

impl Labels {
    /// The labels of `r`'s test matrix.
    pub fn of(r: &StudyResult) -> Self {
        let mut kinds: Vec<(usize, &'static str)> = Vec::new();
        let mut controllers: Vec<ControllerId> = Vec::new();
        for t in &r.tests {
            if !kinds.iter().any(|(i, _)| *i == t.test_index) {
                kinds.push((t.test_index, t.test));
            }
            if !controllers.contains(&t.controller) {
                controllers.push(t.controller.clone());
            }
        }
        let tests = kinds
            .iter()
            .map(|&(i, kind)| {
                let repeats = kinds.iter().filter(|(_, k)| *k == kind).count() > 1;
                let label = if repeats {
                    format!("{kind}{i}")
                } else {
                    kind.to_owned()
                };
                (i, kind, label)
            })
            .collect();
        let mut used: Vec<String> = Vec::new();
        let controllers = controllers
            .into_iter()
            .map(|id| {
                let base = sanitise(id.name());
                let mut label = base.clone();
                let mut k = 2;
                while used.contains(&label) {
                    label = format!("{base}_{k}");
                    k += 1;
                }
                used.push(label.clone());
                (id, label)
            })
            .collect();
        Self { tests, controllers }
    }

    /// The label of test `index`.
    pub fn test(&self, index: usize) -> &str {
        self.tests
            .iter()
            .find(|(i, _, _)| *i == index)
            .map_or("test", |(_, _, l)| l.as_str())
    }

    /// The file label of controller `id`.
    pub fn controller(&self, id: &ControllerId) -> &str {
        self.controllers
            .iter()
            .find(|(n, _)| n == id)
            .map_or("controller", |(_, l)| l.as_str())
    }
}

/// `name` with every character outside ASCII letters, digits, `_` and `-` replaced by `_`
/// (at most 40 characters, never empty).
pub fn sanitise(name: &str) -> String {
    let s: String = name
        .chars()
        .take(40)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "unnamed".to_owned() } else { s }
}

#[cfg(test)]
mod tests {
    use super::sanitise;

    #[test]
    fn names_become_plain_file_labels() {
        assert_eq!(sanitise("tuned_pid"), "tuned_pid");
        assert_eq!(sanitise("my law/2 ζ"), "my_law_2__");
        assert_eq!(sanitise(""), "unnamed");
    }
}
