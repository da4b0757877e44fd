#pragma once
// Evaluating the scalar field on the sample grid (thesis sec. 7.2, Algorithm 3 lines 1-7).
//  - evaluateSharedLists: one neighbour query per block, from the hierarchical hash
//    (particlesNearBox: the particles within h of the block's box); every sample of the
//    block takes its neighbours from that one list (fig. 7.1). A block with an empty list
//    is skipped. Each particle of the list adds its term to the samples within h of it.
//  - evaluateNaive: the reference; one neighbour query per sample.
// Both add a sample's terms in the same order (the hash's cell order), so they give the
// same values bit for bit, and each sample records its nearest particle (its reference
// point for the visibility correction, sec. 7.3). Both need the hash's particles sorted
// (HierarchicalHash::sortParticles) with a radius >= h. Returns the samples evaluated.
// Blocks are evaluated in parallel (OpenMP), each by one thread: values do not depend on
// the number of threads.
#include "core/types.h"
#include "spatial/hierarchical_hash.h"
#include "surface/sample_grid.h"
#include "surface/scalar_field.h"

namespace tomato::surface {

long long evaluateSharedLists(SampleGrid& grid, const spatial::HierarchicalHash& hash,
                              const Vec3Array& particles, const FieldParameters& field);
long long evaluateNaive(SampleGrid& grid, const spatial::HierarchicalHash& hash,
                        const Vec3Array& particles, const FieldParameters& field);

}  // namespace tomato::surface
