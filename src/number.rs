//! The one rule for every number a user gives (command line, `--set`, manifests, model
//! files): a decimal number that is finite. NaN and infinities slip past every range check
//! and make blank pictures, so they are refused here, once, with the text that was given.
//! The lowest layer: everything that reads numbers from people reads them through this.

/// What is wrong with a number's text.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NumberError {
    #[error("`{0}` is not a finite number")]
    NotFinite(String),
    #[error("`{0}` is not a number")]
    NotANumber(String),
}

/// A finite `f32` from `text` (surrounding spaces allowed).
///
/// ```
/// use relieflab::number::parse;
/// assert_eq!(parse(" -30 "), Ok(-30.0));
/// assert!(parse("nan").unwrap_err().to_string().contains("not a finite number"));
/// assert!(parse("1e40").is_err()); // overflows f32 to infinity
/// assert!(parse("ten").unwrap_err().to_string().contains("not a number"));
/// ```
pub fn parse(text: &str) -> Result<f32, NumberError> {
    let text = text.trim();
    match text.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(NumberError::NotFinite(text.to_owned())),
        Err(_) => Err(NumberError::NotANumber(text.to_owned())),
    }
}
