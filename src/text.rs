//! Reading engineers' number files: the fields of a line, as their tools write them.

/// The fields of a data line: separated by commas, or else by semicolons, or else by tabs or
/// spaces (a spreadsheet's export in any locale that keeps the decimal point, or a digitiser's
/// columns), trimmed.
pub fn fields(line: &str) -> Vec<&str> {
    if line.contains(',') {
        line.split(',').map(str::trim).collect()
    } else if line.contains(';') {
        line.split(';').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

/// The numbers of a line, if every field is one (finite).
pub fn numbers(fields: &[&str]) -> Option<Vec<f64>> {
    fields
        .iter()
        .map(|f| f.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commas_semicolons_tabs_and_spaces_separate() {
        assert_eq!(fields("0.5, 100"), vec!["0.5", "100"]);
        assert_eq!(fields("0.5;100"), vec!["0.5", "100"]);
        assert_eq!(fields("0.5\t 100"), vec!["0.5", "100"]);
        assert_eq!(numbers(&fields("0.5 100")), Some(vec![0.5, 100.0]));
        assert_eq!(numbers(&fields("time_s,thrust_n")), None);
    }
}
