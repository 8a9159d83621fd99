//! The constraint structure of the sleigh with a chain of trailers (issue 8): the closure rank
//! of a 20-coordinate chain, certified at a point mod p, and what proves the other models'.

use crate::trailers_fixture::source;
use omni::core::mechanics::ModelSpec;
use omni::NonholonomicModel;
use omni_core::mechanics::constraints::{self, ClosureProof};

fn spec(trailers: usize) -> ModelSpec {
    let input: syn::DeriveInput = syn::parse_str(&source(trailers)).expect("the model parses");
    omni::core::syntax::parse_model(&input)
        .expect("the model is valid")
        .spec
}

#[test]
fn twenty_coordinates_are_bracket_generating() {
    // 17 trailers: brackets up to length 19, certified at a point mod p.
    let spec = spec(17);
    assert_eq!(spec.n(), 20);
    let c = constraints::analyze(&spec);
    assert_eq!(
        (
            c.distribution_rank,
            c.closure_rank,
            c.holonomic,
            c.nonholonomic
        ),
        (2, 20, 0, 18)
    );
    assert_eq!(c.closure_proof, ClosureProof::FullAtPoint);
}

#[test]
fn every_chain_derives_with_a_closure_of_full_rank() {
    for trailers in 0..=4 {
        let eq = omni::core::syntax::equations_from_source(&source(trailers)).expect("derives");
        let c = &eq.constraints;
        assert_eq!(c.closure_rank, trailers + 3, "{trailers} trailers");
        assert_eq!((c.holonomic, c.nonholonomic), (0, trailers + 1));
    }
}

#[test]
fn what_proves_the_closure_ranks_of_the_other_models() {
    // The sleigh: rank 3 = n at a point. The omniwheel: rank 5 of 6, the lower bound at a point
    // and the upper bound by an exact rank of the frame with the brackets that close it.
    let sleigh = crate::sleigh_fixture::Sleigh::equations();
    assert_eq!(sleigh.constraints.closure_proof, ClosureProof::FullAtPoint);
    let omni = omni::models::OmniVehicle::equations();
    assert_eq!(omni.constraints.closure_rank, 5);
    assert_eq!(omni.constraints.closure_proof, ClosureProof::ExactlyClosed);
}
