// sobol_table.cc - the direction numbers of the Sobol' sequence (uq.c) from
// Boost.Random's copy of S. Joe and F. Y. Kuo's new-joe-kuo-6.21201 table
// (primitive polynomials and initial m_i; "Constructing Sobol sequences
// with better two-dimensional projections", SIAM J. Sci. Comput. 30, 2008).
// Only the table is taken from Boost; the recurrence that turns it into
// 32-bit direction numbers is Joe and Kuo's own (their eq. 2 with
// v_k = m_k / 2^k), written here so that the test can compare the points
// against Boost's independent generator (boost::random::sobol).
#include <boost/random/detail/sobol_table.hpp>

#include <cstdint>

#include "solvers.h"

namespace {

struct directions {
    uint32_t v[VF_SOBOL_TABLE_DIM][32];
    directions()
    {
        typedef boost::random::detail::qrng_tables::sobol table;
        for (int k = 0; k < 32; ++k)
            v[0][k] = 1u << (31 - k); // van der Corput
        for (int d = 1; d < VF_SOBOL_TABLE_DIM; ++d) {
            const unsigned poly = table::polynomial(static_cast<std::size_t>(d - 1));
            unsigned s = 0; // the degree
            while ((poly >> (s + 1)) != 0)
                ++s;
            // the inner coefficients a_1..a_{s-1}, a_1 the highest bit (Joe-Kuo's a)
            const unsigned a = (poly >> 1) & ((1u << (s - 1)) - 1u);
            uint32_t m[32];
            for (unsigned k = 0; k < s && k < 32; ++k)
                m[k] = table::minit(static_cast<std::size_t>(d - 1), k);
            for (unsigned k = s; k < 32; ++k) {
                uint32_t x = m[k - s] ^ (m[k - s] << s);
                for (unsigned j = 1; j < s; ++j)
                    if ((a >> (s - 1 - j)) & 1u)
                        x ^= m[k - j] << j;
                m[k] = x;
            }
            for (unsigned k = 0; k < 32; ++k)
                v[d][k] = m[k] << (31 - k);
        }
    }
};

} // namespace

extern "C" const uint32_t *vf_sobol_directions(int dim)
{
    static const directions table; // built once, thread-safe (C++11 statics)
    return (dim >= 0 && dim < VF_SOBOL_TABLE_DIM) ? table.v[dim] : nullptr;
}
