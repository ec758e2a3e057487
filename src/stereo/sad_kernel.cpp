// Hot loop of the block matcher, compiled with -O3 (cmake/stereo.cmake). SSE2 is
// part of every x86-64 CPU, so the SSE2 path needs no -march flag; other CPUs
// take the plain loops, which the compiler vectorises as it can.
#include "sad_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#define HDR_STEREO_USE_SSE2 1
#endif

namespace hdr_stereo {
namespace stereo {

namespace {

constexpr int16_t kMaxCost = 0x7fff;
constexpr int kMaxDisparities = 256;

inline uint8_t absDiff(uint8_t a, uint8_t b) {
  return a > b ? a - b : b - a;
}

// Column sums of one more row: hs[k] += |l - r[k]|.
inline void addRow(int16_t* hs, uint8_t l, const uint8_t* r, int count) {
#ifdef HDR_STEREO_USE_SSE2
  const __m128i zero = _mm_setzero_si128();
  const __m128i lv = _mm_set1_epi8(static_cast<char>(l));
  for (int k = 0; k < count; k += 16) {
    const __m128i rv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r + k));
    const __m128i ad = _mm_or_si128(_mm_subs_epu8(lv, rv), _mm_subs_epu8(rv, lv));
    __m128i* h = reinterpret_cast<__m128i*>(hs + k);
    _mm_store_si128(h, _mm_add_epi16(_mm_load_si128(h), _mm_unpacklo_epi8(ad, zero)));
    _mm_store_si128(h + 1, _mm_add_epi16(_mm_load_si128(h + 1), _mm_unpackhi_epi8(ad, zero)));
  }
#else
  for (int k = 0; k < count; ++k) hs[k] = static_cast<int16_t>(hs[k] + absDiff(l, r[k]));
#endif
}

// One column of the sliding window: moves its column sums hs down one row
// (kUpdate: + |lnew - rnew| - |lold - rold|), adds them to the window SAD and,
// once the window is full (kSubtract), removes the column that left it.
template <bool kUpdate, bool kSubtract>
inline void slideColumn(int16_t* hs, const int16_t* old, int16_t* sad, uint8_t lnew,
                        const uint8_t* rnew, uint8_t lold, const uint8_t* rold, int count) {
#ifdef HDR_STEREO_USE_SSE2
  const __m128i zero = _mm_setzero_si128();
  const __m128i ln = _mm_set1_epi8(static_cast<char>(lnew));
  const __m128i lo = _mm_set1_epi8(static_cast<char>(lold));
  for (int k = 0; k < count; k += 16) {
    __m128i* h = reinterpret_cast<__m128i*>(hs + k);
    __m128i h0 = _mm_load_si128(h);
    __m128i h1 = _mm_load_si128(h + 1);
    if (kUpdate) {
      const __m128i rn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rnew + k));
      const __m128i ro = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rold + k));
      const __m128i an = _mm_or_si128(_mm_subs_epu8(ln, rn), _mm_subs_epu8(rn, ln));
      const __m128i ao = _mm_or_si128(_mm_subs_epu8(lo, ro), _mm_subs_epu8(ro, lo));
      h0 = _mm_add_epi16(h0,
                         _mm_sub_epi16(_mm_unpacklo_epi8(an, zero), _mm_unpacklo_epi8(ao, zero)));
      h1 = _mm_add_epi16(h1,
                         _mm_sub_epi16(_mm_unpackhi_epi8(an, zero), _mm_unpackhi_epi8(ao, zero)));
      _mm_store_si128(h, h0);
      _mm_store_si128(h + 1, h1);
    }
    __m128i* s = reinterpret_cast<__m128i*>(sad + k);
    __m128i s0 = _mm_add_epi16(_mm_load_si128(s), h0);
    __m128i s1 = _mm_add_epi16(_mm_load_si128(s + 1), h1);
    if (kSubtract) {
      const __m128i* o = reinterpret_cast<const __m128i*>(old + k);
      s0 = _mm_sub_epi16(s0, _mm_load_si128(o));
      s1 = _mm_sub_epi16(s1, _mm_load_si128(o + 1));
    }
    _mm_store_si128(s, s0);
    _mm_store_si128(s + 1, s1);
  }
#else
  for (int k = 0; k < count; ++k) {
    if (kUpdate) {
      hs[k] = static_cast<int16_t>(hs[k] + absDiff(lnew, rnew[k]) - absDiff(lold, rold[k]));
    }
    sad[k] = static_cast<int16_t>(sad[k] + hs[k] - (kSubtract ? old[k] : 0));
  }
#endif
}

#ifdef HDR_STEREO_USE_SSE2
inline int16_t horizontalMin(__m128i v) {
  v = _mm_min_epi16(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = _mm_min_epi16(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 3, 0, 1)));
  v = _mm_min_epi16(v, _mm_shufflelo_epi16(v, _MM_SHUFFLE(2, 3, 0, 1)));
  return static_cast<int16_t>(_mm_cvtsi128_si32(v));
}
#endif

// Index of the smallest cost (the first one on ties) and that cost.
inline int bestIndex(const int16_t* sad, int count, int* min_cost) {
#ifdef HDR_STEREO_USE_SSE2
  __m128i min_v = _mm_set1_epi16(kMaxCost);
  __m128i min_k = _mm_setzero_si128();
  __m128i k_v = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
  const __m128i eight = _mm_set1_epi16(8);
  for (int k = 0; k < count; k += 8) {
    const __m128i s = _mm_load_si128(reinterpret_cast<const __m128i*>(sad + k));
    const __m128i lower = _mm_cmpgt_epi16(min_v, s);
    min_v = _mm_min_epi16(min_v, s);
    min_k = _mm_or_si128(_mm_and_si128(lower, k_v), _mm_andnot_si128(lower, min_k));
    k_v = _mm_add_epi16(k_v, eight);
  }
  const int16_t best = horizontalMin(min_v);
  const __m128i is_best = _mm_cmpeq_epi16(min_v, _mm_set1_epi16(best));
  const __m128i candidates = _mm_or_si128(_mm_and_si128(is_best, min_k),
                                          _mm_andnot_si128(is_best, _mm_set1_epi16(kMaxCost)));
  *min_cost = best;
  return horizontalMin(candidates);
#else
  int best_k = 0;
  for (int k = 1; k < count; ++k) {
    if (sad[k] < sad[best_k]) best_k = k;
  }
  *min_cost = sad[best_k];
  return best_k;
#endif
}

// StereoBM's uniqueness test: no cost more than one step from the best may come
// within uniqueness_ratio % of it.
inline bool isUnique(const int16_t* sad, int count, int best_k, int threshold) {
#ifdef HDR_STEREO_USE_SSE2
  const __m128i limit = _mm_set1_epi16(static_cast<int16_t>(threshold + 1));
  const __m128i best = _mm_set1_epi16(static_cast<int16_t>(best_k));
  const __m128i one = _mm_set1_epi16(1);
  const __m128i minus_one = _mm_set1_epi16(-1);
  const __m128i eight = _mm_set1_epi16(8);
  __m128i k_v = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
  __m128i rivals = _mm_setzero_si128();
  for (int k = 0; k < count; k += 8) {
    const __m128i s = _mm_load_si128(reinterpret_cast<const __m128i*>(sad + k));
    const __m128i close = _mm_cmpgt_epi16(limit, s);
    const __m128i step = _mm_sub_epi16(k_v, best);
    const __m128i far = _mm_or_si128(_mm_cmpgt_epi16(step, one), _mm_cmplt_epi16(step, minus_one));
    rivals = _mm_or_si128(rivals, _mm_and_si128(close, far));
    k_v = _mm_add_epi16(k_v, eight);
  }
  return _mm_movemask_epi8(rivals) == 0;
#else
  for (int k = 0; k < count; ++k) {
    if (sad[k] <= threshold && std::abs(k - best_k) > 1) return false;
  }
  return true;
#endif
}

// Right-image minima for the left-right check: the left pixel's cost at index k
// belongs to right pixel (base + k), so both are walked contiguously.
inline void updateRightMin(const int16_t* sad, int16_t* right_min, int count) {
  for (int k = 0; k < count; ++k) right_min[k] = std::min(right_min[k], sad[k]);
}

// Texture energy and clipped count of one pixel, packed so that one running sum
// carries both: |prefiltered - cap| (< 2^16 over any window) + clipped << 16.
inline uint32_t packedTexture(uint8_t prefiltered, uint8_t clipped, int cap) {
  return static_cast<uint32_t>(std::abs(prefiltered - cap)) +
         (static_cast<uint32_t>(clipped) << 16);
}

#ifdef HDR_STEREO_USE_SSE2
// The SSE2 path keeps the window SAD of all disparities in registers (kBlocks
// vectors of 8) while it slides along the row; the running column sums live in
// memory (width x D int16).
#define HDR_STEREO_INLINE inline __attribute__((always_inline))

template <int kBlocks, bool kUpdate, bool kSubtract>
HDR_STEREO_INLINE void slideColumnRegisters(__m128i (&sad)[kBlocks], int16_t* hs,
                                            const int16_t* old, uint8_t lnew, const uint8_t* rnew,
                                            uint8_t lold, const uint8_t* rold) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i ln = _mm_set1_epi8(static_cast<char>(lnew));
  const __m128i lo = _mm_set1_epi8(static_cast<char>(lold));
  for (int b = 0; b < kBlocks; b += 2) {
    __m128i* h = reinterpret_cast<__m128i*>(hs + 8 * b);
    __m128i h0 = _mm_load_si128(h);
    __m128i h1 = _mm_load_si128(h + 1);
    if (kUpdate) {
      const __m128i rn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rnew + 8 * b));
      const __m128i ro = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rold + 8 * b));
      const __m128i an = _mm_or_si128(_mm_subs_epu8(ln, rn), _mm_subs_epu8(rn, ln));
      const __m128i ao = _mm_or_si128(_mm_subs_epu8(lo, ro), _mm_subs_epu8(ro, lo));
      h0 = _mm_add_epi16(h0,
                         _mm_sub_epi16(_mm_unpacklo_epi8(an, zero), _mm_unpacklo_epi8(ao, zero)));
      h1 = _mm_add_epi16(h1,
                         _mm_sub_epi16(_mm_unpackhi_epi8(an, zero), _mm_unpackhi_epi8(ao, zero)));
      _mm_store_si128(h, h0);
      _mm_store_si128(h + 1, h1);
    }
    sad[b] = _mm_add_epi16(sad[b], h0);
    sad[b + 1] = _mm_add_epi16(sad[b + 1], h1);
    if (kSubtract) {
      const __m128i* o = reinterpret_cast<const __m128i*>(old + 8 * b);
      sad[b] = _mm_sub_epi16(sad[b], _mm_load_si128(o));
      sad[b + 1] = _mm_sub_epi16(sad[b + 1], _mm_load_si128(o + 1));
    }
  }
}

// Smallest cost, then the first block holding it: cheaper than carrying
// indices through the minimum.
template <int kBlocks>
HDR_STEREO_INLINE int bestIndexRegisters(const __m128i (&sad)[kBlocks], int* min_cost) {
  __m128i min_v = sad[0];
  for (int b = 1; b < kBlocks; ++b) min_v = _mm_min_epi16(min_v, sad[b]);
  const int16_t best = horizontalMin(min_v);
  *min_cost = best;
  const __m128i best_v = _mm_set1_epi16(best);
  for (int b = 0; b < kBlocks; ++b) {
    const int mask = _mm_movemask_epi8(_mm_cmpeq_epi16(sad[b], best_v));
    if (mask != 0) return 8 * b + __builtin_ctz(static_cast<unsigned>(mask)) / 2;
  }
  return 0;  // not reached: some block holds the minimum
}

// Uniqueness by counting: the costs within the threshold must all be the best
// one and its two neighbours (sad_memory holds the same costs, for those).
template <int kBlocks>
HDR_STEREO_INLINE bool isUniqueRegisters(const __m128i (&sad)[kBlocks], const int16_t* sad_memory,
                                         int count, int best_k, int threshold) {
  const __m128i limit = _mm_set1_epi16(static_cast<int16_t>(threshold + 1));
  __m128i close = _mm_setzero_si128();
  for (int b = 0; b < kBlocks; ++b) close = _mm_sub_epi16(close, _mm_cmpgt_epi16(limit, sad[b]));
  __m128i sum = _mm_madd_epi16(close, _mm_set1_epi16(1));
  sum = _mm_add_epi32(sum, _mm_shuffle_epi32(sum, _MM_SHUFFLE(1, 0, 3, 2)));
  sum = _mm_add_epi32(sum, _mm_shuffle_epi32(sum, _MM_SHUFFLE(2, 3, 0, 1)));
  const int total = _mm_cvtsi128_si32(sum);
  int neighbours = 1;  // the best itself
  if (best_k > 0 && sad_memory[best_k - 1] <= threshold) ++neighbours;
  if (best_k < count - 1 && sad_memory[best_k + 1] <= threshold) ++neighbours;
  return total == neighbours;
}

template <int kBlocks>
HDR_STEREO_INLINE void updateRightMinRegisters(const __m128i (&sad)[kBlocks], int16_t* right_min) {
  for (int b = 0; b < kBlocks; ++b) {
    __m128i* m = reinterpret_cast<__m128i*>(right_min + 8 * b);
    _mm_storeu_si128(m, _mm_min_epi16(_mm_loadu_si128(m), sad[b]));
  }
}
#endif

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

// The decision at one centre column from its costs: winner, uniqueness, subpixel.
inline int16_t decide(const BandSetup& s, bool subpixel, const int16_t* sad, int best_k,
                      int min_cost) {
  int value = 16 * (s.min_disparity + s.count - 1 - best_k);
  if (subpixel && best_k > 0 && best_k < s.count - 1) {
    // Equiangular fit: SAD is V-shaped around its minimum, not parabolic.
    const int towards_larger = sad[best_k - 1];   // cost at disparity + 1
    const int towards_smaller = sad[best_k + 1];  // cost at disparity - 1
    const int denominator = 2 * (std::max(towards_larger, towards_smaller) - min_cost);
    if (denominator > 0) {
      const int numerator = 16 * (towards_smaller - towards_larger);
      // Rounded integer division, either sign.
      value += (numerator >= 0 ? numerator + denominator / 2 : numerator - denominator / 2) /
               denominator;
    }
  }
  return static_cast<int16_t>(value);
}

inline int uniquenessThreshold(const BandSetup& s, int min_cost) {
  const int threshold =
      min_cost + static_cast<int>((static_cast<int64_t>(min_cost) * s.uniqueness_q16) >> 16);
  return std::min<int>(threshold, kMaxCost - 1);
}

template <int kBlocks>
void matchRowBandImpl(const SadKernelConfig& config, const BandSetup& s, const cv::Mat& left,
                      const cv::Mat& right_padded, const cv::Mat& clipped, int row_begin,
                      int row_end, cv::Mat& disparity16, cv::Mat& confidence) {
  const int width = s.width;
  const int count = s.count;
  const int half = s.half;
  const int window = s.window;
  const int offset = s.offset;
  const int cap = s.cap;
  const bool check_right = config.left_right_check;

  cv::Mat column_sums(width, count, CV_16SC1, cv::Scalar(0));
  alignas(16) int16_t sad_memory[kMaxDisparities];
  std::vector<uint32_t> texture_columns(width, 0);
  std::vector<int> energy(width, 0);
  std::vector<int16_t> right_min;
  cv::Mat row_costs;  // width x D costs of the current row, for the left-right check
  if (check_right) {
    right_min.resize(right_padded.cols + count);
    row_costs.create(width, count, CV_16SC1);
  }
  std::vector<int16_t> best_ks(width, 0);

  // The band's first row: column sums from scratch.
  for (int r = row_begin - half; r <= row_begin + half; ++r) {
    const uint8_t* l = left.ptr<uint8_t>(r);
    const uint8_t* rp = right_padded.ptr<uint8_t>(r) + offset;
    const uint8_t* c = clipped.ptr<uint8_t>(r);
    for (int x = s.sad_begin; x < width; ++x)
      addRow(column_sums.ptr<int16_t>(x), l[x], rp + x, count);
    for (int x = 0; x < width; ++x) texture_columns[x] += packedTexture(l[x], c[x], cap);
  }

  for (int y = row_begin; y < row_end; ++y) {
    const bool update = y > row_begin;
    const int new_row = y + half;
    const int old_row = update ? y - half - 1 : new_row;
    const uint8_t* l_new = left.ptr<uint8_t>(new_row);
    const uint8_t* l_old = left.ptr<uint8_t>(old_row);
    const uint8_t* r_new = right_padded.ptr<uint8_t>(new_row) + offset;
    const uint8_t* r_old = right_padded.ptr<uint8_t>(old_row) + offset;
    int16_t* disparity_row = disparity16.ptr<int16_t>(y);
    float* confidence_row = confidence.ptr<float>(y);
    std::fill(disparity_row, disparity_row + width, s.invalid);
    std::fill(confidence_row, confidence_row + half, 0.0f);
    std::fill(confidence_row + width - half, confidence_row + width, 0.0f);
    if (update) {
      const uint8_t* c_new = clipped.ptr<uint8_t>(new_row);
      const uint8_t* c_old = clipped.ptr<uint8_t>(old_row);
      for (int x = 0; x < width; ++x) {
        texture_columns[x] +=
            packedTexture(l_new[x], c_new[x], cap) - packedTexture(l_old[x], c_old[x], cap);
      }
    }
    textureRow(s, config.max_clipped_count, texture_columns.data(), confidence_row, energy.data());
    if (check_right) std::fill(right_min.begin(), right_min.end(), kMaxCost);

#ifdef HDR_STEREO_USE_SSE2
    __m128i sad[kBlocks];
    for (int b = 0; b < kBlocks; ++b) sad[b] = _mm_setzero_si128();
#else
    int16_t* sad = sad_memory;
    std::fill(sad, sad + count, 0);
#endif
    for (int x = s.sad_begin; x < width; ++x) {
      int16_t* hs = column_sums.ptr<int16_t>(x);
      const bool full = x >= s.sad_begin + window;
      const int16_t* old = full ? column_sums.ptr<int16_t>(x - window) : nullptr;
#ifdef HDR_STEREO_USE_SSE2
      if (update) {
        if (full) {
          slideColumnRegisters<kBlocks, true, true>(sad, hs, old, l_new[x], r_new + x, l_old[x],
                                                    r_old + x);
        } else {
          slideColumnRegisters<kBlocks, true, false>(sad, hs, old, l_new[x], r_new + x, l_old[x],
                                                     r_old + x);
        }
      } else if (full) {
        slideColumnRegisters<kBlocks, false, true>(sad, hs, old, 0, nullptr, 0, nullptr);
      } else {
        slideColumnRegisters<kBlocks, false, false>(sad, hs, old, 0, nullptr, 0, nullptr);
      }
#else
      if (update) {
        if (full) {
          slideColumn<true, true>(hs, old, sad, l_new[x], r_new + x, l_old[x], r_old + x, count);
        } else {
          slideColumn<true, false>(hs, old, sad, l_new[x], r_new + x, l_old[x], r_old + x, count);
        }
      } else if (full) {
        slideColumn<false, true>(hs, old, sad, 0, nullptr, 0, nullptr, count);
      } else {
        slideColumn<false, false>(hs, old, sad, 0, nullptr, 0, nullptr, count);
      }
#endif
      if (x < s.sad_begin + window - 1) continue;
      const int xc = x - half;
      // This column's costs in memory: kept for the whole row when the
      // left-right check needs its neighbours' costs, else scratch.
      int16_t* costs = check_right ? row_costs.ptr<int16_t>(xc) : sad_memory;
#ifdef HDR_STEREO_USE_SSE2
      const bool decide_here =
          xc >= s.match_begin && xc < s.full_end && energy[xc] >= s.texture_threshold;
      if (check_right || decide_here) {
        for (int b = 0; b < kBlocks; ++b) {
          _mm_store_si128(reinterpret_cast<__m128i*>(costs + 8 * b), sad[b]);
        }
      }
      if (check_right) updateRightMinRegisters<kBlocks>(sad, right_min.data() + xc + offset);
      if (!decide_here) continue;
#else
      if (costs != sad) std::copy(sad, sad + count, costs);
      if (check_right) updateRightMin(sad, right_min.data() + xc + offset, count);
      if (xc < s.match_begin || xc >= s.full_end || energy[xc] < s.texture_threshold) continue;
#endif
      int min_cost = 0;
      int best_k = 0;
      const int16_t* decision_costs = costs;
      alignas(16) int16_t masked[kMaxDisparities];
      if (xc < s.full_begin) {
        // Left border: only the disparities whose window fits in the right image.
        const int first_k = s.min_disparity + count - 1 - xc + half;
#ifdef HDR_STEREO_USE_SSE2
        __m128i masked_sad[kBlocks];
        const __m128i first_v = _mm_set1_epi16(static_cast<int16_t>(first_k));
        const __m128i max_v = _mm_set1_epi16(kMaxCost);
        __m128i k_v = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
        for (int b = 0; b < kBlocks; ++b) {
          const __m128i cut = _mm_cmpgt_epi16(first_v, k_v);
          masked_sad[b] = _mm_or_si128(_mm_and_si128(cut, max_v), _mm_andnot_si128(cut, sad[b]));
          _mm_store_si128(reinterpret_cast<__m128i*>(masked + 8 * b), masked_sad[b]);
          k_v = _mm_add_epi16(k_v, _mm_set1_epi16(8));
        }
        best_k = bestIndexRegisters<kBlocks>(masked_sad, &min_cost);
        // A minimum on the cut-off is no minimum: the match may lie beyond it.
        if (best_k == first_k) continue;
        if (s.uniqueness_q16 > 0 && !isUniqueRegisters<kBlocks>(masked_sad, masked, count, best_k,
                                                                uniquenessThreshold(s, min_cost))) {
          continue;
        }
#else
        std::copy(costs, costs + count, masked);
        std::fill(masked, masked + first_k, kMaxCost);
        best_k = bestIndex(masked, count, &min_cost);
        // A minimum on the cut-off is no minimum: the match may lie beyond it.
        if (best_k == first_k) continue;
        if (s.uniqueness_q16 > 0 &&
            !isUnique(masked, count, best_k, uniquenessThreshold(s, min_cost))) {
          continue;
        }
#endif
        decision_costs = masked;
      } else {
#ifdef HDR_STEREO_USE_SSE2
        best_k = bestIndexRegisters<kBlocks>(sad, &min_cost);
        if (s.uniqueness_q16 > 0 && !isUniqueRegisters<kBlocks>(sad, costs, count, best_k,
                                                                uniquenessThreshold(s, min_cost))) {
          continue;
        }
#else
        best_k = bestIndex(costs, count, &min_cost);
        if (s.uniqueness_q16 > 0 &&
            !isUnique(costs, count, best_k, uniquenessThreshold(s, min_cost))) {
          continue;
        }
#endif
      }
      disparity_row[xc] = decide(s, config.subpixel, decision_costs, best_k, min_cost);
      best_ks[xc] = static_cast<int16_t>(best_k);
    }

    if (check_right) {
      // Consistent when the right pixel's best cost (over all left pixels that
      // see it) is reached within left_right_max_diff of this disparity: the
      // cost of (xc + j, k - j) belongs to the same right pixel.
      const int first_x = s.sad_begin + half;
      const int last_x = width - 1 - half;
      for (int xc = s.match_begin; xc < s.full_end; ++xc) {
        if (disparity_row[xc] == s.invalid) continue;
        const int k = best_ks[xc];
        const int right_best = right_min[xc + offset + k];
        bool consistent = false;
        for (int j = -config.left_right_max_diff; j <= config.left_right_max_diff && !consistent;
             ++j) {
          const int xj = xc + j;
          const int kj = k - j;
          if (xj < first_x || xj > last_x || kj < 0 || kj >= count) continue;
          consistent = row_costs.ptr<int16_t>(xj)[kj] <= right_best;
        }
        if (!consistent) disparity_row[xc] = s.invalid;
      }
    }
  }
}

}  // namespace

void matchRowBand(const SadKernelConfig& config, const cv::Mat& left, const cv::Mat& right_padded,
                  int pad_left, const cv::Mat& clipped, int row_begin, int row_end,
                  cv::Mat& disparity16, cv::Mat& confidence) {
  BandSetup s;
  s.width = left.cols;
  s.count = config.num_disparities;
  s.half = config.window_size / 2;
  s.window = config.window_size;
  CV_Assert(s.count % 16 == 0 && s.count <= kMaxDisparities);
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

  switch (s.count / 8) {
#define HDR_STEREO_BLOCKS(n)                                                                     \
  case n:                                                                                        \
    matchRowBandImpl<n>(config, s, left, right_padded, clipped, row_begin, row_end, disparity16, \
                        confidence);                                                             \
    break;
    HDR_STEREO_BLOCKS(2)
    HDR_STEREO_BLOCKS(4)
    HDR_STEREO_BLOCKS(6)
    HDR_STEREO_BLOCKS(8)
    HDR_STEREO_BLOCKS(10)
    HDR_STEREO_BLOCKS(12)
    HDR_STEREO_BLOCKS(14)
    HDR_STEREO_BLOCKS(16)
    HDR_STEREO_BLOCKS(18)
    HDR_STEREO_BLOCKS(20)
    HDR_STEREO_BLOCKS(22)
    HDR_STEREO_BLOCKS(24)
    HDR_STEREO_BLOCKS(26)
    HDR_STEREO_BLOCKS(28)
    HDR_STEREO_BLOCKS(30)
    HDR_STEREO_BLOCKS(32)
#undef HDR_STEREO_BLOCKS
    default:
      CV_Error(cv::Error::StsBadArg, "num_disparities must be a multiple of 16 up to 256");
  }
}

}  // namespace stereo
}  // namespace hdr_stereo
