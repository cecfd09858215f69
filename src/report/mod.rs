//! Report files: the self-contained HTML rendering of the Markdown report
//! and the run manifest. The Markdown is the one source; the HTML is
//! rendered from it, so both carry the same numbers.

pub mod criteria;
pub mod html;
pub mod manifest;
