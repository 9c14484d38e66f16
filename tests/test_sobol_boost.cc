// test_sobol_boost.cc - the Sobol' points of uq.c (Joe-Kuo's table through
// our own recurrence and Gray-code indexing) against Boost.Random's own
// generator, boost::random::sobol, an independent implementation: the
// first 4096 points in 64 dimensions, bit for bit, and random access
// (point i computed alone) at large indices against Boost's discard().
// Boost's engine leaves out the point 0 (the origin): its n-th point is
// our point n + 1.
#include <boost/random/sobol.hpp>

#include <cstdint>
#include <cstdio>

extern "C" {
#include "vibroforce/uq.h"
}

int main()
{
    const int dim = VF_SOBOL_MAX_DIM;
    long failed = 0, checked = 0;
    boost::random::sobol_engine<uint32_t, 32> eng(dim);
    for (uint32_t i = 1; i <= 4096; ++i) {
        uint32_t x[VF_SOBOL_MAX_DIM];
        vf_sobol_point_u32(i, dim, x);
        for (int d = 0; d < dim; ++d) {
            const uint32_t b = eng();
            ++checked;
            if (x[d] != b) {
                if (failed < 5)
                    std::printf("point %u dim %d: ours %08x, boost %08x\n", i, d, x[d], b);
                ++failed;
            }
        }
    }
    const uint32_t far[] = {123457u, 1u << 20, (1u << 31) + 12345u};
    for (uint32_t i : far) {
        boost::random::sobol_engine<uint32_t, 32> e(dim);
        e.discard(static_cast<uintmax_t>(i - 1) * dim);
        uint32_t x[VF_SOBOL_MAX_DIM];
        vf_sobol_point_u32(i, dim, x);
        for (int d = 0; d < dim; ++d) {
            const uint32_t b = e();
            ++checked;
            if (x[d] != b) {
                if (failed < 10)
                    std::printf("point %u dim %d: ours %08x, boost %08x\n", i, d, x[d], b);
                ++failed;
            }
        }
    }
    std::printf("sobol against boost: %ld coordinates compared\n", checked);
    std::printf("%ld passed, %ld failed\n", checked - failed, failed);
    return failed ? 1 : 0;
}
