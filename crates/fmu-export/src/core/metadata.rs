//! A model's metadata as an exported FMU needs it: the GUID and the instantiationToken, hashes of
//! the declaration worked out when the FMU is compiled (guid.rs), handed out after the
//! declaration's checks, which run once per process.

use super::access::check_declaration;
use super::errors::DeclarationError;
use super::guid::{declaration_hash, uuid_text, Standard};
use crate::model::FmuModel;
use std::any::TypeId;
use std::marker::PhantomData;
use std::sync::Mutex;

/// `M`'s declaration hashes, evaluated by the compiler.
struct Hashes<M>(PhantomData<M>);

impl<M: FmuModel> Hashes<M> {
    const FMI2: u128 = declaration_hash(&M::INFO, Standard::Fmi2);
    const FMI3: u128 = declaration_hash(&M::INFO, Standard::Fmi3);
}

/// One entry per model type seen by this process (in an FMU binary: one): its GUID and
/// instantiationToken, or why its declaration is broken.
type TokenCache = Vec<(
    TypeId,
    Result<(&'static str, &'static str), DeclarationError>,
)>;
static TOKENS: Mutex<TokenCache> = Mutex::new(Vec::new());

fn tokens<M: FmuModel>() -> Result<(&'static str, &'static str), DeclarationError> {
    let key = TypeId::of::<M>();
    // A poisoned lock only means a panic elsewhere while holding it; the cache stays consistent
    // because entries are pushed whole.
    let mut cache = TOKENS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, t)) = cache.iter().find(|(k, _)| *k == key) {
        return t.clone();
    }
    // Leaked once per model type: the strings live as long as the library.
    let leak = |h: u128| &*Box::leak(uuid_text(h).into_boxed_str());
    let t =
        check_declaration(&M::INFO).map(|()| (leak(Hashes::<M>::FMI2), leak(Hashes::<M>::FMI3)));
    cache.push((key, t.clone()));
    t
}

/// `M`'s GUID (or why its declaration is broken).
pub fn guid<M: FmuModel>() -> Result<&'static str, DeclarationError> {
    tokens::<M>().map(|t| t.0)
}

/// `M`'s FMI 3.0 instantiationToken (or why its declaration is broken).
pub fn instantiation_token<M: FmuModel>() -> Result<&'static str, DeclarationError> {
    tokens::<M>().map(|t| t.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::example::Oscillator;

    #[test]
    fn tokens_are_computed_once_and_equal_those_of_the_xml() {
        let a = guid::<Oscillator>().unwrap();
        let b = guid::<Oscillator>().unwrap();
        assert!(
            std::ptr::eq(a, b),
            "the second call must return the cached string"
        );
        assert_eq!(a, crate::fmi2::xml::guid(&Oscillator::INFO).unwrap());
        assert_eq!(
            instantiation_token::<Oscillator>().unwrap(),
            crate::fmi3::xml::instantiation_token(&Oscillator::INFO).unwrap()
        );
        let xml = crate::fmi2::xml::model_description(&Oscillator::INFO).unwrap();
        assert!(xml.contains(&format!("guid=\"{a}\"")), "{xml}");
    }
}
