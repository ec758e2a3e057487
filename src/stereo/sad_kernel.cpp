// Hot loop of the block matcher, compiled with -O3 (cmake/stereo.cmake). The row
// loop (sad_kernel_rows.inc) is compiled once per lane type the target has:
// portable (plain int16 arrays, any CPU); on x86-64 SSE2 (part of every x86-64
// CPU), AVX2 (16 int16 lanes; compiled here under `#pragma GCC
// target("avx2")`, so the build stays plain x86-64 and only CPUs that report
// AVX2 at run time take it) and AVX-512BW (32 lanes, likewise); on AArch64
// NEON (8 lanes, part of every AArch64 CPU). All paths give bit-identical
// disparities and confidences.
#include "sad_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__x86_64__) && defined(__SSE2__)
#include <immintrin.h>
#define HDR_STEREO_HAVE_SSE2 1
// The AVX2 path needs GCC's per-function target (GCC 9 on Noetic has it).
#if defined(__GNUC__) && !defined(__clang__)
#define HDR_STEREO_HAVE_AVX2 1
#endif
#endif

#if defined(__aarch64__)
#include <arm_neon.h>
#define HDR_STEREO_HAVE_NEON 1
#endif

namespace hdr_stereo::stereo {

namespace {

constexpr int16_t kMaxCost = 0x7fff;
constexpr int kMaxDisparities = 256;
// right_first before any column: left of every window, so the costs are read.
constexpr int16_t kNoColumn = -0x7fff;

// Texture energy and clipped count of one pixel, packed so that one running sum
// carries both: |prefiltered - cap| (< 2^16 over any window) + clipped << 16.
inline uint32_t packedTexture(uint8_t prefiltered, uint8_t clipped, int cap) {
  return static_cast<uint32_t>(std::abs(prefiltered - cap)) +
         (static_cast<uint32_t>(clipped) << 16);
}

// Everything one band needs, decided once per call.
struct BandSetup {
  int width, count, half, window, offset, full_begin, full_end, sad_begin, cap, min_disparity;
  int match_begin;  // first column matched: full_begin, or earlier with border_search
  int16_t invalid;
  int texture_threshold;  // smallest integer energy that passes
  int uniqueness_q16;     // uniqueness_ratio / 100 in 1/65536
};

// Texture energy (with the clipped rule) of every centre column of one row.
inline void textureRow(const BandSetup& s, int max_clipped, const uint32_t* texture_columns,
                       float* confidence_row, int* energy_row) {
  uint32_t sum = 0;
  for (int x = 0; x < s.window - 1; ++x) sum += texture_columns[x];
  for (int x = s.window - 1; x < s.width; ++x) {
    sum += texture_columns[x];
    if (x >= s.window) sum -= texture_columns[x - s.window];
    const int xc = x - s.half;
    const int energy =
        static_cast<int>(sum >> 16) > max_clipped ? 0 : static_cast<int>(sum & 0xffff);
    energy_row[xc] = energy;
    confidence_row[xc] = static_cast<float>(energy);
  }
}

// One row's decisions, from what the column loop found per centre column xc in
// [begin, end): the winner best_k (-1: none, the column stays invalid), its
// cost and the costs one index either side. Here the disparity and the
// subpixel step (the equiangular fit: SAD is V-shaped around its minimum, not
// parabolic) are formed in one pass without a branch: the column loop only
// stores, since branches on the uniqueness outcome or on the sign of the fit
// are as good as random, and each mispredicted one cost the work of the
// columns after it. The fit's rounded division is done in float (faster than
// idiv and exact: both operands are integers below 2^20, and a quotient that is
// no integer lies at least 1/denominator > 2^-17 from one, far more than the
// float rounding error of a quotient of at most 9, < 2^-20). IEEE division and
// truncation give the same bits in a scalar or a vector register, so every path
// agrees, however the compiler vectorises this loop.
inline void decisionRow(const BandSetup& s, bool subpixel, const int32_t* __restrict best_ks,
                        const int32_t* __restrict min_costs, const int32_t* __restrict larger_costs,
                        const int32_t* __restrict smaller_costs, int begin, int end,
                        int16_t* __restrict disparity_row) {
  // Masks (all ones or zero) instead of conditions, so that the loop vectorises.
  const int top = s.min_disparity + s.count - 1;
  const int last_k = s.count - 1;
  const int invalid = s.invalid;
  const int fit_wanted = subpixel ? -1 : 0;
  for (int xc = begin; xc < end; ++xc) {
    const int best_k = best_ks[xc];
    const int towards_larger = larger_costs[xc];    // cost at disparity + 1
    const int towards_smaller = smaller_costs[xc];  // cost at disparity - 1
    const int half_denominator = std::max(towards_larger, towards_smaller) - min_costs[xc];
    const int numerator = 16 * (towards_smaller - towards_larger);
    // numerator >= 0 ? numerator + half : numerator - half.
    const int sign = -static_cast<int>(numerator < 0);
    const int rounded = numerator + ((half_denominator ^ sign) - sign);
    const int fit = fit_wanted & -static_cast<int>(best_k > 0) &
                    -static_cast<int>(best_k < last_k) & -static_cast<int>(half_denominator > 0);
    // Where there is no fit: 0 / 1.
    const int step =
        static_cast<int>(static_cast<float>(rounded & fit) /
                         static_cast<float>((2 * half_denominator & fit) | (1 & ~fit)));
    const int none = -static_cast<int>(best_k < 0);
    disparity_row[xc] =
        static_cast<int16_t>(((16 * (top - best_k) + step) & ~none) | (invalid & none));
  }
}

inline int uniquenessThreshold(const BandSetup& s, int min_cost) {
  const int threshold =
      min_cost + static_cast<int>((static_cast<int64_t>(min_cost) * s.uniqueness_q16) >> 16);
  return std::min<int>(threshold, kMaxCost - 1);
}

// Left-right check of one row. Consistent when the right pixel's best cost
// (over all left pixels that see it) is reached within left_right_max_diff of
// this disparity: the cost of (xc + j, k - j) belongs to the same right pixel.
// right_first holds the first left column reaching that best cost, which
// decides most pixels without reading the costs: beyond the window on the
// right, no column in the window reaches it; inside the window, one does. Only
// when it lies left of the window can a later tie fall inside, so the window's
// costs are read.
void leftRightCheck(const SadKernelConfig& config, const BandSetup& s, const cv::Mat& row_costs,
                    const std::vector<int16_t>& right_min, const std::vector<int16_t>& right_first,
                    const std::vector<int16_t>& best_ks, int16_t* disparity_row) {
  const int first_x = s.sad_begin + s.half;
  const int last_x = s.width - 1 - s.half;
  const int max_diff = config.left_right_max_diff;
  const int16_t invalid = s.invalid;
  for (int xc = s.match_begin; xc < s.full_end; ++xc) {
    // Most columns are decided by right_first alone, without a branch on it:
    // where the disparity is invalid, k is a stale winner (still in range) and
    // the outcome is discarded. Only the rare ties left of the window branch.
    const int16_t disparity = disparity_row[xc];
    const int k = best_ks[xc];
    const int first_left = right_first[xc + s.offset + k];
    disparity_row[xc] = first_left > xc + max_diff ? invalid : disparity;
    if (!(first_left < xc - max_diff && disparity != invalid)) continue;
    const int right_best = right_min[xc + s.offset + k];
    bool consistent = false;
    for (int j = -max_diff; j <= max_diff && !consistent; ++j) {
      const int xj = xc + j;
      const int kj = k - j;
      if (xj < first_x || xj > last_x || kj < 0 || kj >= s.count) continue;
      consistent = row_costs.ptr<int16_t>(xj)[kj] <= right_best;
    }
    if (!consistent) disparity_row[xc] = s.invalid;
  }
}

// The lane types. Each gives the same int16 operations (wrapping add/sub, min,
// compare to all-ones masks) on kLanes lanes.

// Plain arrays: the reference, and the path of CPUs without SSE2.
namespace portable {
struct Lanes {
  static constexpr int kLanes = 8;
  struct Reg {
    int16_t v[kLanes];
  };
  using Mask = Reg;
  static Reg zero() { return set1(0); }
  static Reg set1(int16_t value) {
    Reg r;
    for (int i = 0; i < kLanes; ++i) r.v[i] = value;
    return r;
  }
  static Reg iota() {
    Reg r;
    for (int i = 0; i < kLanes; ++i) r.v[i] = static_cast<int16_t>(i);
    return r;
  }
  static Reg load(const int16_t* p) {
    Reg r;
    std::memcpy(r.v, p, sizeof(r.v));
    return r;
  }
  static Reg loadu(const int16_t* p) { return load(p); }
  static void store(int16_t* p, const Reg& r) { std::memcpy(p, r.v, sizeof(r.v)); }
  static void storeu(int16_t* p, const Reg& r) { store(p, r); }
  template <typename Op>
  static Reg map(const Reg& a, const Reg& b, Op op) {
    Reg r;
    for (int i = 0; i < kLanes; ++i) r.v[i] = static_cast<int16_t>(op(a.v[i], b.v[i]));
    return r;
  }
  static Reg add(const Reg& a, const Reg& b) {
    return map(a, b, [](int x, int y) { return x + y; });
  }
  static Reg sub(const Reg& a, const Reg& b) {
    return map(a, b, [](int x, int y) { return x - y; });
  }
  static Reg min(const Reg& a, const Reg& b) {
    return map(a, b, [](int x, int y) { return std::min(x, y); });
  }
  static Reg greater(const Reg& a, const Reg& b) {
    return map(a, b, [](int x, int y) { return x > y ? -1 : 0; });
  }
  // mask ? a : b, lane by lane (mask all ones or zero).
  static Reg select(const Reg& mask, const Reg& a, const Reg& b) {
    Reg r;
    for (int i = 0; i < kLanes; ++i) r.v[i] = mask.v[i] ? a.v[i] : b.v[i];
    return r;
  }
  static Mask emptyMask() { return zero(); }
  // Lanes 1.. of a, then lane 0 of next: a row of lanes moved down by one.
  static Reg shiftIn(const Reg& a, const Reg& next) {
    Reg r;
    for (int i = 0; i + 1 < kLanes; ++i) r.v[i] = a.v[i + 1];
    r.v[kLanes - 1] = next.v[0];
    return r;
  }
  static int16_t firstLane(const Reg& a) { return a.v[0]; }
  static void cleanUpper() {}
  static Reg absDiff(uint8_t l, const uint8_t* r) {
    Reg d;
    for (int i = 0; i < kLanes; ++i) d.v[i] = static_cast<int16_t>(std::abs(l - r[i]));
    return d;
  }
  static void absDiff2(uint8_t l, const uint8_t* r, Reg* d0, Reg* d1) {
    *d0 = absDiff(l, r);
    *d1 = absDiff(l, r + kLanes);
  }
  static int16_t horizontalMin(const Reg& a) { return *std::min_element(a.v, a.v + kLanes); }
  static Reg broadcastMin(const Reg& a) { return set1(horizontalMin(a)); }
  static Reg equal(const Reg& a, const Reg& b) {
    return map(a, b, [](int x, int y) { return x == y ? -1 : 0; });
  }
  // (a * b) >> 16 of the lanes as unsigned 16-bit numbers.
  static Reg mulhiUnsigned(const Reg& a, const Reg& b) {
    return map(a, b, [](int x, int y) {
      return static_cast<int>(
          (static_cast<uint32_t>(static_cast<uint16_t>(x)) * static_cast<uint16_t>(y)) >> 16);
    });
  }
  // Bit i of the result: lane i of the masks a then b (all ones or zero).
  static uint64_t maskBits2(const Reg& a, const Reg& b) {
    uint64_t bits = 0;
    for (int i = 0; i < kLanes; ++i) {
      bits |= static_cast<uint64_t>(a.v[i] != 0) << i;
      bits |= static_cast<uint64_t>(b.v[i] != 0) << (kLanes + i);
    }
    return bits;
  }
};
#include "sad_kernel_rows.inc"
}  // namespace portable

#ifdef HDR_STEREO_HAVE_SSE2
inline int16_t horizontalMin128(__m128i v) {
  v = _mm_min_epi16(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = _mm_min_epi16(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 3, 0, 1)));
  v = _mm_min_epi16(v, _mm_shufflelo_epi16(v, _MM_SHUFFLE(2, 3, 0, 1)));
  return static_cast<int16_t>(_mm_cvtsi128_si32(v));
}

// The int16 lane operations that SSE2 and AVX2 spell alike, but for the
// intrinsics' prefix (_mm, _mm256) and whole-register suffix (si128, si256).
// clang-format off
#define HDR_STEREO_INT16_LANE_OPS(P, SI)                                                         \
  static Reg zero() { return P##_setzero_##SI(); }                                               \
  static Reg set1(int16_t value) { return P##_set1_epi16(value); }                               \
  static Reg load(const int16_t* p) { return P##_load_##SI(reinterpret_cast<const Reg*>(p)); }   \
  static Reg loadu(const int16_t* p) { return P##_loadu_##SI(reinterpret_cast<const Reg*>(p)); } \
  static void store(int16_t* p, Reg r) { P##_store_##SI(reinterpret_cast<Reg*>(p), r); }         \
  static void storeu(int16_t* p, Reg r) { P##_storeu_##SI(reinterpret_cast<Reg*>(p), r); }       \
  static Reg add(Reg a, Reg b) { return P##_add_epi16(a, b); }                                   \
  static Reg sub(Reg a, Reg b) { return P##_sub_epi16(a, b); }                                   \
  static Reg min(Reg a, Reg b) { return P##_min_epi16(a, b); }                                   \
  static Reg greater(Reg a, Reg b) { return P##_cmpgt_epi16(a, b); }                            \
  static Reg equal(Reg a, Reg b) { return P##_cmpeq_epi16(a, b); }                               \
  static Reg mulhiUnsigned(Reg a, Reg b) { return P##_mulhi_epu16(a, b); }                       \
  static Reg emptyMask() { return zero(); }
// clang-format on

inline __m128i absDiffBytes128(__m128i a, __m128i b) {
  return _mm_or_si128(_mm_subs_epu8(a, b), _mm_subs_epu8(b, a));
}

namespace sse2 {
struct Lanes {
  static constexpr int kLanes = 8;
  using Reg = __m128i;
  using Mask = Reg;
  HDR_STEREO_INT16_LANE_OPS(_mm, si128)
  static Reg iota() { return _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7); }
  static Reg select(Reg mask, Reg a, Reg b) {
    return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
  }
  static Reg shiftIn(Reg a, Reg next) {
    return _mm_or_si128(_mm_srli_si128(a, 2), _mm_slli_si128(next, 14));
  }
  static int16_t firstLane(Reg a) { return static_cast<int16_t>(_mm_cvtsi128_si32(a)); }
  static void cleanUpper() {}
  static Reg absDiff(uint8_t l, const uint8_t* r) {
    const __m128i rv = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(r));
    const __m128i d = absDiffBytes128(_mm_set1_epi8(static_cast<char>(l)), rv);
    return _mm_unpacklo_epi8(d, _mm_setzero_si128());
  }
  static void absDiff2(uint8_t l, const uint8_t* r, Reg* d0, Reg* d1) {
    const __m128i rv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r));
    const __m128i d = absDiffBytes128(_mm_set1_epi8(static_cast<char>(l)), rv);
    *d0 = _mm_unpacklo_epi8(d, _mm_setzero_si128());
    *d1 = _mm_unpackhi_epi8(d, _mm_setzero_si128());
  }
  static int16_t horizontalMin(Reg a) { return horizontalMin128(a); }
  static Reg broadcastMin(Reg v) {
    v = _mm_min_epi16(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2)));
    v = _mm_min_epi16(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_min_epi16(v, _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, _MM_SHUFFLE(2, 3, 0, 1)),
                                                _MM_SHUFFLE(2, 3, 0, 1)));
  }
  // Signed saturation keeps all-ones lanes all ones: one byte per lane, a then b.
  static uint64_t maskBits2(Reg a, Reg b) {
    return static_cast<uint32_t>(_mm_movemask_epi8(_mm_packs_epi16(a, b)));
  }
};
#include "sad_kernel_rows.inc"
}  // namespace sse2
#endif  // HDR_STEREO_HAVE_SSE2

#ifdef HDR_STEREO_HAVE_AVX2
// Everything defined from here to pop_options is compiled for AVX2; the
// library's other code (and the std templates it instantiates) stays baseline.
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
struct Lanes {
  static constexpr int kLanes = 16;
  using Reg = __m256i;
  using Mask = Reg;
  HDR_STEREO_INT16_LANE_OPS(_mm256, si256)
  static Reg iota() {
    return _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  }
  static Reg select(Reg mask, Reg a, Reg b) { return _mm256_blendv_epi8(b, a, mask); }
  // alignr shifts within 128-bit halves: the permute supplies each half's successor.
  static Reg shiftIn(Reg a, Reg next) {
    return _mm256_alignr_epi8(_mm256_permute2x128_si256(a, next, 0x21), a, 2);
  }
  static int16_t firstLane(Reg a) {
    return static_cast<int16_t>(_mm_cvtsi128_si32(_mm256_castsi256_si128(a)));
  }
  static void cleanUpper() { _mm256_zeroupper(); }
  static Reg absDiff(uint8_t l, const uint8_t* r) {
    const __m128i rv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r));
    return _mm256_cvtepu8_epi16(absDiffBytes128(_mm_set1_epi8(static_cast<char>(l)), rv));
  }
  static void absDiff2(uint8_t l, const uint8_t* r, Reg* d0, Reg* d1) {
    const __m256i rv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r));
    const __m256i lv = _mm256_set1_epi8(static_cast<char>(l));
    const __m256i d = _mm256_or_si256(_mm256_subs_epu8(lv, rv), _mm256_subs_epu8(rv, lv));
    *d0 = _mm256_cvtepu8_epi16(_mm256_castsi256_si128(d));
    *d1 = _mm256_cvtepu8_epi16(_mm256_extracti128_si256(d, 1));
  }
  // Costs are never negative, so the unsigned minimum (one phminposuw) is theirs.
  static int16_t horizontalMin(Reg a) {
    return static_cast<int16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(
        _mm_min_epi16(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1)))));
  }
  // The same minimum in every lane, without a round trip through a scalar register.
  static Reg broadcastMin(Reg a) {
    return _mm256_broadcastw_epi16(
        _mm_minpos_epu16(_mm_min_epi16(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1))));
  }
  // packs interleaves the 128-bit halves (a lo, b lo, a hi, b hi); the permute
  // puts a's lanes before b's.
  static uint64_t maskBits2(Reg a, Reg b) {
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packs_epi16(a, b), 0xd8);
    return static_cast<uint32_t>(_mm256_movemask_epi8(packed));
  }
};
#include "sad_kernel_rows.inc"
}  // namespace avx2
#pragma GCC pop_options

// AVX-512BW: 32 int16 lanes, so 64 disparities take two registers instead of
// four, comparisons give bit masks (no pack and movemask), and the left-right
// minima move by one lane in one two-source permute. Compiled per function as AVX2
// is; needs the disparity count to be a multiple of 32 (the dispatcher sends
// others to the AVX2 path). Loads and stores unaligned: the matcher's buffers
// are 64-byte aligned on OpenCV 4, where they cost nothing, but need not be.
#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512bw")
namespace avx512 {
alignas(64) constexpr int16_t kIota[32] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10,
                                           11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
                                           22, 23, 24, 25, 26, 27, 28, 29, 30, 31};
// The halves of a register, without _mm512_castsi512_si256 and the plain
// extract: GCC 12 spells both with an "undefined" register that
// -Wmaybe-uninitialized reports. The copy compiles to a register rename.
inline __m256i lowerHalf(__m512i v) {
  __m256i low;
  std::memcpy(&low, &v, sizeof(low));
  return low;
}
inline __m256i upperHalf(__m512i v) {
  return _mm512_maskz_extracti64x4_epi64(0xff, v, 1);
}
alignas(64) constexpr int16_t kShiftIndex[32] = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11,
                                                 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22,
                                                 23, 24, 25, 26, 27, 28, 29, 30, 31, 32};
struct Lanes {
  static constexpr int kLanes = 32;
  using Reg = __m512i;
  using Mask = __mmask32;  // bit i: lane i
  static Reg zero() { return _mm512_setzero_si512(); }
  static Reg set1(int16_t value) { return _mm512_set1_epi16(value); }
  static Reg iota() { return loadu(kIota); }
  static Reg load(const int16_t* p) { return _mm512_loadu_si512(p); }
  static Reg loadu(const int16_t* p) { return _mm512_loadu_si512(p); }
  static void store(int16_t* p, Reg r) { _mm512_storeu_si512(p, r); }
  static void storeu(int16_t* p, Reg r) { _mm512_storeu_si512(p, r); }
  static Reg add(Reg a, Reg b) { return _mm512_add_epi16(a, b); }
  static Reg sub(Reg a, Reg b) { return _mm512_sub_epi16(a, b); }
  static Reg min(Reg a, Reg b) { return _mm512_min_epi16(a, b); }
  static Mask greater(Reg a, Reg b) { return _mm512_cmpgt_epi16_mask(a, b); }
  static Mask equal(Reg a, Reg b) { return _mm512_cmpeq_epi16_mask(a, b); }
  static Reg mulhiUnsigned(Reg a, Reg b) { return _mm512_mulhi_epu16(a, b); }
  static Reg select(Mask mask, Reg a, Reg b) { return _mm512_mask_blend_epi16(mask, b, a); }
  static Mask emptyMask() { return 0; }
  // Lane i takes lane i + 1 of the pair (a, next): one two-source permute.
  static Reg shiftIn(Reg a, Reg next) {
    return _mm512_permutex2var_epi16(a, loadu(kShiftIndex), next);
  }
  static int16_t firstLane(Reg a) {
    return static_cast<int16_t>(_mm_cvtsi128_si32(_mm256_castsi256_si128(lowerHalf(a))));
  }
  static void cleanUpper() { _mm256_zeroupper(); }
  static Reg absDiff(uint8_t l, const uint8_t* r) {
    const __m256i rv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r));
    const __m256i lv = _mm256_set1_epi8(static_cast<char>(l));
    return _mm512_cvtepu8_epi16(
        _mm256_or_si256(_mm256_subs_epu8(lv, rv), _mm256_subs_epu8(rv, lv)));
  }
  static void absDiff2(uint8_t l, const uint8_t* r, Reg* d0, Reg* d1) {
    const __m512i rv = _mm512_loadu_si512(r);
    const __m512i lv = _mm512_set1_epi8(static_cast<char>(l));
    const __m512i d = _mm512_or_si512(_mm512_subs_epu8(lv, rv), _mm512_subs_epu8(rv, lv));
    *d0 = _mm512_cvtepu8_epi16(lowerHalf(d));
    *d1 = _mm512_cvtepu8_epi16(upperHalf(d));
  }
  static int16_t horizontalMin(Reg a) {
    const __m256i m = _mm256_min_epi16(lowerHalf(a), upperHalf(a));
    return static_cast<int16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(
        _mm_min_epi16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1)))));
  }
  static Reg broadcastMin(Reg a) {
    const __m256i m = _mm256_min_epi16(lowerHalf(a), upperHalf(a));
    // The zero-masked form: the plain one spells an "undefined" register (see lowerHalf).
    return _mm512_maskz_broadcastw_epi16(
        ~__mmask32{0},
        _mm_minpos_epu16(_mm_min_epi16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1))));
  }
  static uint64_t maskBits2(Mask a, Mask b) {
    return static_cast<uint64_t>(a) | (static_cast<uint64_t>(b) << 32);
  }
};
#include "sad_kernel_rows.inc"
}  // namespace avx512
#pragma GCC pop_options
#endif  // HDR_STEREO_HAVE_AVX2

#ifdef HDR_STEREO_HAVE_NEON
// AArch64 Advanced SIMD: 8 int16 lanes, as SSE2, with the operations the
// row loop needs spelled in NEON (wrapping add/sub, signed min and compares
// to all-ones lanes, as the other paths). Hand-written rather than through a
// portable SIMD library: the row loop is already written once against these
// ~25 operations, so NEON is one more lane type and no new dependency.
namespace neon {
alignas(16) constexpr int16_t kIota[8] = {0, 1, 2, 3, 4, 5, 6, 7};
// Bit i of byte i % 8: the weights that turn all-ones bytes into a bit mask.
alignas(16) constexpr uint8_t kBitWeights[16] = {1, 2, 4, 8, 16, 32, 64, 128,
                                                 1, 2, 4, 8, 16, 32, 64, 128};
struct Lanes {
  static constexpr int kLanes = 8;
  using Reg = int16x8_t;
  using Mask = Reg;
  static Reg zero() { return vdupq_n_s16(0); }
  static Reg set1(int16_t value) { return vdupq_n_s16(value); }
  static Reg iota() { return vld1q_s16(kIota); }
  static Reg load(const int16_t* p) { return vld1q_s16(p); }
  static Reg loadu(const int16_t* p) { return vld1q_s16(p); }
  static void store(int16_t* p, Reg r) { vst1q_s16(p, r); }
  static void storeu(int16_t* p, Reg r) { vst1q_s16(p, r); }
  static Reg add(Reg a, Reg b) { return vaddq_s16(a, b); }
  static Reg sub(Reg a, Reg b) { return vsubq_s16(a, b); }
  static Reg min(Reg a, Reg b) { return vminq_s16(a, b); }
  static Reg greater(Reg a, Reg b) { return vreinterpretq_s16_u16(vcgtq_s16(a, b)); }
  static Reg equal(Reg a, Reg b) { return vreinterpretq_s16_u16(vceqq_s16(a, b)); }
  // (a * b) >> 16 as unsigned: widening products, then their upper halves
  // (the odd 16-bit elements, little-endian) of both.
  static Reg mulhiUnsigned(Reg a, Reg b) {
    const uint16x8_t ua = vreinterpretq_u16_s16(a);
    const uint16x8_t ub = vreinterpretq_u16_s16(b);
    const uint32x4_t low = vmull_u16(vget_low_u16(ua), vget_low_u16(ub));
    const uint32x4_t high = vmull_high_u16(ua, ub);
    return vreinterpretq_s16_u16(
        vuzp2q_u16(vreinterpretq_u16_u32(low), vreinterpretq_u16_u32(high)));
  }
  static Reg select(Reg mask, Reg a, Reg b) { return vbslq_s16(vreinterpretq_u16_s16(mask), a, b); }
  static Mask emptyMask() { return zero(); }
  static Reg shiftIn(Reg a, Reg next) { return vextq_s16(a, next, 1); }
  static int16_t firstLane(Reg a) { return vgetq_lane_s16(a, 0); }
  static void cleanUpper() {}
  static Reg absDiff(uint8_t l, const uint8_t* r) {
    return vreinterpretq_s16_u16(vabdl_u8(vdup_n_u8(l), vld1_u8(r)));
  }
  static void absDiff2(uint8_t l, const uint8_t* r, Reg* d0, Reg* d1) {
    const uint8x16_t rv = vld1q_u8(r);
    const uint8x16_t lv = vdupq_n_u8(l);
    *d0 = vreinterpretq_s16_u16(vabdl_u8(vget_low_u8(lv), vget_low_u8(rv)));
    *d1 = vreinterpretq_s16_u16(vabdl_high_u8(lv, rv));
  }
  static int16_t horizontalMin(Reg a) { return vminvq_s16(a); }
  static Reg broadcastMin(Reg a) { return vdupq_n_s16(vminvq_s16(a)); }
  // All-ones lanes narrowed to all-ones bytes (a then b), weighted by their
  // bit and summed per half: bit i is lane i of a, bit 8 + i lane i of b.
  static uint64_t maskBits2(Reg a, Reg b) {
    const uint8x16_t bytes =
        vcombine_u8(vmovn_u16(vreinterpretq_u16_s16(a)), vmovn_u16(vreinterpretq_u16_s16(b)));
    const uint8x16_t bits = vandq_u8(bytes, vld1q_u8(kBitWeights));
    return static_cast<uint64_t>(vaddv_u8(vget_low_u8(bits))) |
           (static_cast<uint64_t>(vaddv_u8(vget_high_u8(bits))) << 8);
  }
};
#include "sad_kernel_rows.inc"
}  // namespace neon
#endif  // HDR_STEREO_HAVE_NEON

}  // namespace

bool sadKernelAvailable(SadKernel kernel) {
  switch (kernel) {
    case SadKernel::kAuto:
    case SadKernel::kPortable:
      return true;
    case SadKernel::kSse2:
#ifdef HDR_STEREO_HAVE_SSE2
      return true;
#else
      return false;
#endif
    case SadKernel::kAvx2:
#ifdef HDR_STEREO_HAVE_AVX2
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
    case SadKernel::kAvx512:
#ifdef HDR_STEREO_HAVE_AVX2
      // The OS must save the zmm and mask registers too: GCC's check includes that.
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512bw");
#else
      return false;
#endif
    case SadKernel::kNeon:
#ifdef HDR_STEREO_HAVE_NEON
      return true;  // Advanced SIMD is part of every AArch64 CPU
#else
      return false;
#endif
  }
  return false;
}

const char* sadKernelName(SadKernel kernel) {
  return common::enumName(kSadKernelNames, kernel, "?");
}

namespace {

// kAuto's choice, decided once: HDR_STEREO_SAD_KERNEL if set, else the widest
// path the CPU runs.
SadKernel automaticSadKernel() {
  static const SadKernel chosen = [] {
    const char* forced = std::getenv("HDR_STEREO_SAD_KERNEL");
    if (forced != nullptr && *forced != '\0' && std::string(forced) != "auto") {
      const SadKernel k = common::parseEnum(kSadKernelNames, "HDR_STEREO_SAD_KERNEL", forced);
      if (!sadKernelAvailable(k)) {
        throw std::invalid_argument(std::string("HDR_STEREO_SAD_KERNEL = ") + forced +
                                    ": this CPU or build has no such path");
      }
      return k;
    }
    if (sadKernelAvailable(SadKernel::kNeon)) return SadKernel::kNeon;
    if (sadKernelAvailable(SadKernel::kAvx512)) return SadKernel::kAvx512;
    if (sadKernelAvailable(SadKernel::kAvx2)) return SadKernel::kAvx2;
    if (sadKernelAvailable(SadKernel::kSse2)) return SadKernel::kSse2;
    return SadKernel::kPortable;
  }();
  return chosen;
}

}  // namespace

SadKernel resolveSadKernel(SadKernel requested) {
  if (requested == SadKernel::kAuto) return automaticSadKernel();
  if (!sadKernelAvailable(requested)) {
    throw std::invalid_argument(std::string("sad_kernel = ") + sadKernelName(requested) +
                                ": this CPU or build has no such path");
  }
  return requested;
}

void matchRowBand(const SadKernelConfig& config, const cv::Mat& left, const cv::Mat& right_padded,
                  int pad_left, const cv::Mat& clipped, int row_begin, int row_end,
                  cv::Mat& disparity16, cv::Mat& confidence) {
  BandSetup s;
  s.width = left.cols;
  s.count = config.num_disparities;
  s.half = config.window_size / 2;
  s.window = config.window_size;
  CV_Assert(s.count % 16 == 0 && s.count <= kMaxDisparities);
  CV_Assert(s.width < 0x7fff);  // columns are int16 lanes in the left-right check
  CV_Assert(row_begin >= s.half && row_end <= left.rows - s.half);
  if (row_begin >= row_end) return;
  // Padded right column of left column x at k = 0.
  s.offset = pad_left - config.min_disparity - s.count + 1;
  CV_Assert(s.offset >= 0 && s.width - 1 + s.offset + s.count <= right_padded.cols);
  // Columns whose whole disparity range lies inside the right image.
  s.full_begin = std::max(s.half, config.min_disparity + s.count - 1 + s.half);
  s.full_end = std::min(s.width - s.half, s.width - s.half + config.min_disparity);
  // Without the left-right check, costs left of the first full window serve nothing.
  // Left-border columns searched over the disparities that fit, when asked,
  // from where at least kMinBorderDisparities of them do.
  s.match_begin = config.border_search
                      ? std::min(s.full_begin, std::max(s.half, config.min_disparity + s.half - 1 +
                                                                    config.min_border_disparities))
                      : s.full_begin;
  // Costs left of the first matched window serve nothing, unless the
  // left-right check needs them.
  s.sad_begin =
      config.left_right_check ? 0 : std::max(0, std::min(s.match_begin, s.width) - s.half);
  s.invalid = static_cast<int16_t>(16 * (config.min_disparity - 1));
  s.cap = config.cap;
  s.min_disparity = config.min_disparity;
  // energy is an integer: energy >= threshold  <=>  energy >= ceil(threshold); and > 0 always.
  s.texture_threshold = std::max(1, static_cast<int>(std::ceil(config.texture_threshold)));
  s.uniqueness_q16 = static_cast<int>(std::lround(config.uniqueness_ratio / 100.0 * 65536.0));

  // The path's band function, then one call.
  void (*match_band)(const SadKernelConfig&, const BandSetup&, const cv::Mat&, const cv::Mat&,
                     const cv::Mat&, int, int, cv::Mat&, cv::Mat&) = portable::matchBand;
  switch (resolveSadKernel(config.kernel)) {
#ifdef HDR_STEREO_HAVE_AVX2
    case SadKernel::kAvx512:
      // Disparity counts of an odd number of 16s fill no whole 32-lane register.
      match_band = s.count % avx512::kLanes == 0 ? avx512::matchBand : avx2::matchBand;
      break;
    case SadKernel::kAvx2:
      match_band = avx2::matchBand;
      break;
#endif
#ifdef HDR_STEREO_HAVE_SSE2
    case SadKernel::kSse2:
      match_band = sse2::matchBand;
      break;
#endif
#ifdef HDR_STEREO_HAVE_NEON
    case SadKernel::kNeon:
      match_band = neon::matchBand;
      break;
#endif
    default:
      break;
  }
  match_band(config, s, left, right_padded, clipped, row_begin, row_end, disparity16, confidence);
}

}  // namespace hdr_stereo::stereo
