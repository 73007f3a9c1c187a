//! The documents against the code: docs/ARCHITECTURE.md names every module, and the numbers the
//! documents quote are what the commands print (docs/FMI.md, "Tests").

#[path = "../common/mod.rs"]
mod common;

mod architecture_doc;
mod doc_numbers;
