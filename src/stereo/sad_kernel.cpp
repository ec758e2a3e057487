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
// belongs to right pixel (base + k), so both arrays are walked contiguously.
inline void updateRightBest(const int16_t* sad, int16_t* right_min, int16_t* right_k, int count) {
#ifdef HDR_STEREO_USE_SSE2
  const __m128i eight = _mm_set1_epi16(8);
  __m128i k_v = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
  for (int k = 0; k < count; k += 8) {
    const __m128i s = _mm_load_si128(reinterpret_cast<const __m128i*>(sad + k));
    __m128i* m = reinterpret_cast<__m128i*>(right_min + k);
    __m128i* i = reinterpret_cast<__m128i*>(right_k + k);
    const __m128i m_v = _mm_loadu_si128(m);
    const __m128i lower = _mm_cmpgt_epi16(m_v, s);
    _mm_storeu_si128(m, _mm_min_epi16(m_v, s));
    _mm_storeu_si128(
        i, _mm_or_si128(_mm_and_si128(lower, k_v), _mm_andnot_si128(lower, _mm_loadu_si128(i))));
    k_v = _mm_add_epi16(k_v, eight);
  }
#else
  for (int k = 0; k < count; ++k) {
    if (sad[k] < right_min[k]) {
      right_min[k] = sad[k];
      right_k[k] = static_cast<int16_t>(k);
    }
  }
#endif
}

// Texture energy and clipped count of one pixel, packed so that one running sum
// carries both: |prefiltered - cap| (< 2^16 over any window) + clipped << 16.
inline uint32_t packedTexture(uint8_t prefiltered, uint8_t clipped, int cap) {
  return static_cast<uint32_t>(std::abs(prefiltered - cap)) +
         (static_cast<uint32_t>(clipped) << 16);
}

}  // namespace

void matchRowBand(const SadKernelConfig& config, const cv::Mat& left, const cv::Mat& right_padded,
                  int pad_left, const cv::Mat& clipped, int row_begin, int row_end,
                  cv::Mat& disparity16, cv::Mat& confidence) {
  const int width = left.cols;
  const int count = config.num_disparities;
  const int half = config.window_size / 2;
  const int window = config.window_size;
  CV_Assert(count % 16 == 0 && count <= kMaxDisparities);
  CV_Assert(row_begin >= half && row_end <= left.rows - half);
  if (row_begin >= row_end) return;
  // Padded right column of left column x at k = 0.
  const int offset = pad_left - config.min_disparity - count + 1;
  CV_Assert(offset >= 0 && width - 1 + offset + count <= right_padded.cols);
  // Columns whose whole disparity range lies inside the right image.
  const int full_begin = std::max(half, config.min_disparity + count - 1 + half);
  const int full_end = std::min(width - half, width - half + config.min_disparity);
  const int16_t invalid = static_cast<int16_t>(16 * (config.min_disparity - 1));
  const int cap = config.cap;

  cv::Mat column_sums(width, count, CV_16SC1, cv::Scalar(0));
  alignas(16) int16_t sad[kMaxDisparities];
  std::vector<uint32_t> texture_columns(width, 0);
  std::vector<int16_t> right_min, right_k;
  if (config.left_right_check) {
    right_min.resize(right_padded.cols + count);
    right_k.resize(right_padded.cols + count);
  }
  std::vector<int16_t> best_ks(width, 0);

  // The band's first row: column sums from scratch.
  for (int r = row_begin - half; r <= row_begin + half; ++r) {
    const uint8_t* l = left.ptr<uint8_t>(r);
    const uint8_t* rp = right_padded.ptr<uint8_t>(r) + offset;
    const uint8_t* c = clipped.ptr<uint8_t>(r);
    for (int x = 0; x < width; ++x) {
      addRow(column_sums.ptr<int16_t>(x), l[x], rp + x, count);
      texture_columns[x] += packedTexture(l[x], c[x], cap);
    }
  }

  for (int y = row_begin; y < row_end; ++y) {
    const bool update = y > row_begin;
    const int new_row = y + half;
    const int old_row = update ? y - half - 1 : new_row;
    const uint8_t* l_new = left.ptr<uint8_t>(new_row);
    const uint8_t* l_old = left.ptr<uint8_t>(old_row);
    const uint8_t* r_new = right_padded.ptr<uint8_t>(new_row) + offset;
    const uint8_t* r_old = right_padded.ptr<uint8_t>(old_row) + offset;
    const uint8_t* c_new = clipped.ptr<uint8_t>(new_row);
    const uint8_t* c_old = clipped.ptr<uint8_t>(old_row);
    int16_t* disparity_row = disparity16.ptr<int16_t>(y);
    float* confidence_row = confidence.ptr<float>(y);
    std::fill(disparity_row, disparity_row + width, invalid);
    std::fill(confidence_row, confidence_row + width, 0.0f);
    std::memset(sad, 0, sizeof(sad));
    if (config.left_right_check) std::fill(right_min.begin(), right_min.end(), kMaxCost);
    uint32_t texture_sum = 0;

    for (int x = 0; x < width; ++x) {
      int16_t* hs = column_sums.ptr<int16_t>(x);
      const int16_t* old = x >= window ? column_sums.ptr<int16_t>(x - window) : nullptr;
      if (update) {
        if (old) {
          slideColumn<true, true>(hs, old, sad, l_new[x], r_new + x, l_old[x], r_old + x, count);
        } else {
          slideColumn<true, false>(hs, old, sad, l_new[x], r_new + x, l_old[x], r_old + x, count);
        }
        texture_columns[x] +=
            packedTexture(l_new[x], c_new[x], cap) - packedTexture(l_old[x], c_old[x], cap);
      } else if (old) {
        slideColumn<false, true>(hs, old, sad, 0, nullptr, 0, nullptr, count);
      } else {
        slideColumn<false, false>(hs, old, sad, 0, nullptr, 0, nullptr, count);
      }
      texture_sum += texture_columns[x];
      if (x >= window) texture_sum -= texture_columns[x - window];
      if (x < window - 1) continue;

      const int xc = x - half;
      const int clipped_count = static_cast<int>(texture_sum >> 16);
      const float energy = clipped_count > config.max_clipped_count
                               ? 0.0f
                               : static_cast<float>(texture_sum & 0xffff);
      confidence_row[xc] = energy;
      if (config.left_right_check) {
        updateRightBest(sad, right_min.data() + xc + offset, right_k.data() + xc + offset, count);
      }
      if (xc < full_begin || xc >= full_end || !(energy > 0.0f) ||
          energy < config.texture_threshold) {
        continue;
      }
      int min_cost = 0;
      const int best_k = bestIndex(sad, count, &min_cost);
      if (config.uniqueness_ratio > 0.0) {
        const int threshold = std::min<int>(
            min_cost + static_cast<int>(min_cost * config.uniqueness_ratio / 100.0), kMaxCost - 1);
        if (!isUnique(sad, count, best_k, threshold)) continue;
      }
      const int disparity = config.min_disparity + count - 1 - best_k;
      int value = 16 * disparity;
      if (config.subpixel && best_k > 0 && best_k < count - 1) {
        // Equiangular fit: SAD is V-shaped around its minimum, not parabolic.
        const int towards_larger = sad[best_k - 1];   // cost at disparity + 1
        const int towards_smaller = sad[best_k + 1];  // cost at disparity - 1
        const int denominator = 2 * (std::max(towards_larger, towards_smaller) - min_cost);
        if (denominator > 0) {
          value += static_cast<int>(
              std::lround(16.0 * (towards_smaller - towards_larger) / denominator));
        }
      }
      disparity_row[xc] = static_cast<int16_t>(value);
      best_ks[xc] = static_cast<int16_t>(best_k);
    }

    if (config.left_right_check) {
      for (int xc = full_begin; xc < full_end; ++xc) {
        if (disparity_row[xc] == invalid) continue;
        const int k = best_ks[xc];
        if (std::abs(right_k[xc + offset + k] - k) > config.left_right_max_diff) {
          disparity_row[xc] = invalid;
        }
      }
    }
  }
}

}  // namespace stereo
}  // namespace hdr_stereo
