/* crossdyn (private): element-wise kernels built twice, for the baseline
 * x86-64 (SSE2) and for AVX2, the variant chosen at load time (GCC's
 * target_clones, an ifunc of glibc). AVX2 without FMA: with C11's
 * -ffp-contract=off nothing is contracted either way, each element gets
 * the same operations in the same order, so both variants give the same
 * bits (issue #26: the speed changes are bit-identical). Elsewhere the
 * attribute is empty. */
#ifndef CROSSDYN_CORE_SIMD_IMPL_H
#define CROSSDYN_CORE_SIMD_IMPL_H

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__linux__) && !defined(XD_NO_VECTOR_CLONES)
#define XD_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define XD_VECTOR_CLONES
#endif

#endif
