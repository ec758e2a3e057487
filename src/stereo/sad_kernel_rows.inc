// The block matcher's row loop, written once against a lane type `Lanes` (int16
// lanes in a register, see sad_kernel.cpp) and compiled once per instruction set:
// sad_kernel.cpp includes this file inside one namespace per path (portable,
// SSE2, AVX2 and AVX-512BW under `#pragma GCC target`), after defining that
// path's Lanes. All arithmetic is int16 in the same order on every path, so the
// paths agree bit for bit (test_stereo_sad_kernel checks it). No include
// guard: included per path.

#define HDR_STEREO_INLINE inline __attribute__((always_inline))

using Reg = Lanes::Reg;
using Mask = Lanes::Mask;  // a lane-wise comparison: Reg of all-ones lanes, or a bit mask
constexpr int kLanes = Lanes::kLanes;

// Column sums of one more row: hs[k] += |l - r[k]|.
template <int kRegs>
HDR_STEREO_INLINE void addRow(int16_t* hs, uint8_t l, const uint8_t* r) {
  for (int b = 0; b < kRegs; ++b) {
    Lanes::store(hs + kLanes * b,
                 Lanes::add(Lanes::load(hs + kLanes * b), Lanes::absDiff(l, r + kLanes * b)));
  }
}

// |l - r[k]| for the 2 kLanes costs of registers b and b + 1 (one byte load),
// or for register b alone when it is the last one.
template <int kRegs>
HDR_STEREO_INLINE void absDiffs(int b, uint8_t l, const uint8_t* r, Reg* d0, Reg* d1) {
  if (b + 1 < kRegs) {
    Lanes::absDiff2(l, r + kLanes * b, d0, d1);
  } else {
    *d0 = Lanes::absDiff(l, r + kLanes * b);
    *d1 = Lanes::zero();  // unused
  }
}

// One column of the sliding window, all disparities in registers: moves the
// column sums hs down one row (kUpdate: + |lnew - rnew| - |lold - rold|), adds
// them to the window SAD and, once the window is full (kSubtract), removes the
// column that left it.
template <int kRegs, bool kUpdate, bool kSubtract>
HDR_STEREO_INLINE void slideColumn(Reg (&sad)[kRegs], int16_t* hs, const int16_t* old, uint8_t lnew,
                                   const uint8_t* rnew, uint8_t lold, const uint8_t* rold) {
  for (int b = 0; b < kRegs; b += 2) {
    Reg n[2], o[2];
    if (kUpdate) {
      absDiffs<kRegs>(b, lnew, rnew, &n[0], &n[1]);
      absDiffs<kRegs>(b, lold, rold, &o[0], &o[1]);
    }
    for (int i = 0; i < 2 && b + i < kRegs; ++i) {
      Reg h = Lanes::load(hs + kLanes * (b + i));
      if (kUpdate) {
        h = Lanes::add(h, Lanes::sub(n[i], o[i]));
        Lanes::store(hs + kLanes * (b + i), h);
      }
      sad[b + i] = Lanes::add(sad[b + i], h);
      if (kSubtract) sad[b + i] = Lanes::sub(sad[b + i], Lanes::load(old + kLanes * (b + i)));
    }
  }
}

// One bit per cost index k (bit k % 64 of word k / 64): set where the lane of
// mask (all ones or zero) is set. Two registers' bits never straddle a word.
constexpr int kMaskWords = (kMaxDisparities + 63) / 64;
template <int kRegs>
HDR_STEREO_INLINE void maskBits(const Mask (&mask)[kRegs], uint64_t (&bits)[kMaskWords]) {
  for (uint64_t& word : bits) word = 0;
  for (int b = 0; b < kRegs; b += 2) {
    const uint64_t pair =
        Lanes::maskBits2(mask[b], b + 1 < kRegs ? mask[b + 1] : Lanes::emptyMask());
    const int first = kLanes * b;
    bits[first / 64] |= pair << (first % 64);
  }
}

// Smallest cost, then the first index holding it (the first on ties), from the
// bits of the costs not above it: no branch depends on where the minimum lies.
template <int kRegs>
HDR_STEREO_INLINE int bestIndex(const Reg (&sad)[kRegs], int* min_cost) {
  Reg min_v = sad[0];
  for (int b = 1; b < kRegs; ++b) min_v = Lanes::min(min_v, sad[b]);
  const int16_t best = Lanes::horizontalMin(min_v);
  *min_cost = best;
  const Reg above_best = Lanes::set1(static_cast<int16_t>(best + 1));  // best < kMaxCost
  Mask at_best[kRegs];
  for (int b = 0; b < kRegs; ++b) at_best[b] = Lanes::greater(above_best, sad[b]);
  uint64_t bits[kMaskWords];
  maskBits<kRegs>(at_best, bits);
  for (int w = 0; w < kMaskWords; ++w) {
    if (bits[w] != 0) return 64 * w + __builtin_ctzll(bits[w]);
  }
  return 0;  // not reached: some lane holds the minimum
}

// StereoBM's uniqueness test: no cost within the threshold but the best one and
// its two neighbours.
template <int kRegs>
HDR_STEREO_INLINE bool isUnique(const Reg (&sad)[kRegs], int best_k, int threshold) {
  const Reg limit = Lanes::set1(static_cast<int16_t>(threshold + 1));
  Mask close[kRegs];
  for (int b = 0; b < kRegs; ++b) close[b] = Lanes::greater(limit, sad[b]);
  uint64_t bits[kMaskWords];
  maskBits<kRegs>(close, bits);
  uint64_t others = 0;
  for (int w = 0; w < kMaskWords; ++w) {
    // Bits best_k - 1 .. best_k + 1 of this word cleared.
    const int low = best_k - 1 - 64 * w;
    const uint64_t neighbours =
        low >= 64 || low < -2 ? 0 : (low >= 0 ? uint64_t{7} << low : uint64_t{7} >> -low);
    others |= bits[w] & ~neighbours;
  }
  return others == 0;
}

// bestIndex and isUnique in one, for up to 64 costs (one mask word), with a
// shorter dependency chain: the minimum is broadcast and the threshold formed
// in vector registers (no round trip through a scalar register), and the
// uniqueness test takes the winner's bit from the mask (lowest set bit) rather
// than from its index. Same results: threshold = min(best + best * q >> 16,
// kMaxCost - 1) as uniquenessThreshold (q < 2^16 here, so the product's upper
// half is the shift); best < kMaxCost, so nothing overflows.
template <int kRegs>
HDR_STEREO_INLINE int decideWord(const Reg (&sad)[kRegs], bool test_uniqueness, Reg q, bool q_full,
                                 int* min_cost, bool* unique) {
  static_assert(kRegs * kLanes <= 64, "one mask word");
  Reg min_v = sad[0];
  for (int b = 1; b < kRegs; ++b) min_v = Lanes::min(min_v, sad[b]);
  min_v = Lanes::broadcastMin(min_v);
  *min_cost = Lanes::firstLane(min_v);
  Mask at_best[kRegs];
  for (int b = 0; b < kRegs; ++b) at_best[b] = Lanes::equal(sad[b], min_v);
  uint64_t best_bits[kMaskWords];
  maskBits<kRegs>(at_best, best_bits);
  if (test_uniqueness) {
    // limit = threshold + 1: min(best + best * q >> 16, kMaxCost - 1) + 1.
    // q = 2^16 (uniqueness_ratio 100) has no 16-bit lane: best * q >> 16 = best.
    const Reg product = q_full ? min_v : Lanes::mulhiUnsigned(min_v, q);
    const Reg excess = Lanes::min(product, Lanes::sub(Lanes::set1(kMaxCost - 1), min_v));
    const Reg limit = Lanes::add(Lanes::add(min_v, excess), Lanes::set1(1));
    Mask close[kRegs];
    for (int b = 0; b < kRegs; ++b) close[b] = Lanes::greater(limit, sad[b]);
    uint64_t close_bits[kMaskWords];
    maskBits<kRegs>(close, close_bits);
    const uint64_t first = best_bits[0] & (~best_bits[0] + 1);  // the winner's bit
    *unique = (close_bits[0] & ~(first | (first << 1) | (first >> 1))) == 0;
  }
  return __builtin_ctzll(best_bits[0]);
}

// decideWord for 65 to 128 costs (two mask words, 128 disparities of a
// Bumblebee XB3's 1280x960): the same broadcast minimum and vector threshold;
// the winner is the lowest set bit over both words, and the uniqueness test
// clears the winner's neighbours by index, as isUnique (they may straddle the
// words). Same results as bestIndex and isUnique.
template <int kRegs>
HDR_STEREO_INLINE int decideTwoWords(const Reg (&sad)[kRegs], bool test_uniqueness, Reg q,
                                     bool q_full, int* min_cost, bool* unique) {
  static_assert(kRegs * kLanes > 64 && kRegs * kLanes <= 128, "two mask words");
  Reg min_v = sad[0];
  for (int b = 1; b < kRegs; ++b) min_v = Lanes::min(min_v, sad[b]);
  min_v = Lanes::broadcastMin(min_v);
  *min_cost = Lanes::firstLane(min_v);
  Mask at_best[kRegs];
  for (int b = 0; b < kRegs; ++b) at_best[b] = Lanes::equal(sad[b], min_v);
  uint64_t best_bits[kMaskWords];
  maskBits<kRegs>(at_best, best_bits);
  const int best_k =
      best_bits[0] != 0 ? __builtin_ctzll(best_bits[0]) : 64 + __builtin_ctzll(best_bits[1]);
  if (test_uniqueness) {
    const Reg product = q_full ? min_v : Lanes::mulhiUnsigned(min_v, q);
    const Reg excess = Lanes::min(product, Lanes::sub(Lanes::set1(kMaxCost - 1), min_v));
    const Reg limit = Lanes::add(Lanes::add(min_v, excess), Lanes::set1(1));
    Mask close[kRegs];
    for (int b = 0; b < kRegs; ++b) close[b] = Lanes::greater(limit, sad[b]);
    uint64_t close_bits[kMaskWords];
    maskBits<kRegs>(close, close_bits);
    uint64_t others = 0;
    for (int w = 0; w < 2; ++w) {
      const int low = best_k - 1 - 64 * w;
      const uint64_t neighbours =
          low >= 64 || low < -2 ? 0 : (low >= 0 ? uint64_t{7} << low : uint64_t{7} >> -low);
      others |= close_bits[w] & ~neighbours;
    }
    *unique = others == 0;
  }
  return best_k;
}

// Right-image minima for the left-right check: the left pixel's cost at index k
// belongs to right pixel (base + k), so both are walked contiguously. With each
// minimum, the first left column that reaches it: columns come in increasing
// order, so only a strictly smaller cost moves it. The minima of right pixels
// base .. base + D - 1 stay in registers (lane k: pixel base + k): the next
// column's window is this one moved by one pixel, which in memory would be a
// load overlapping the last store by all but one lane, a store-forwarding
// stall per column. Pixel base is final here (no later column reaches it), so
// it goes to memory and the lanes move down by one; the pixel entering at the
// top was reached by no column yet.
template <int kRegs>
struct RightMinima {
  Reg min[kRegs], first[kRegs];
  Reg none_min, none_first;

  RightMinima() : none_min(Lanes::set1(kMaxCost)), none_first(Lanes::set1(kNoColumn)) {
    for (int b = 0; b < kRegs; ++b) {
      min[b] = none_min;
      first[b] = none_first;
    }
  }

  HDR_STEREO_INLINE void update(const Reg (&sad)[kRegs], Reg column, int16_t* right_min,
                                int16_t* right_first) {
    for (int b = 0; b < kRegs; ++b) {
      first[b] = Lanes::select(Lanes::greater(min[b], sad[b]), column, first[b]);
      min[b] = Lanes::min(min[b], sad[b]);
    }
    *right_min = Lanes::firstLane(min[0]);
    *right_first = Lanes::firstLane(first[0]);
    for (int b = 0; b + 1 < kRegs; ++b) {
      min[b] = Lanes::shiftIn(min[b], min[b + 1]);
      first[b] = Lanes::shiftIn(first[b], first[b + 1]);
    }
    min[kRegs - 1] = Lanes::shiftIn(min[kRegs - 1], none_min);
    first[kRegs - 1] = Lanes::shiftIn(first[kRegs - 1], none_first);
  }

  // After the row's last column: the pixels still in registers (from base).
  void flush(int16_t* right_min, int16_t* right_first) const {
    for (int b = 0; b < kRegs; ++b) {
      Lanes::storeu(right_min + kLanes * b, min[b]);
      Lanes::storeu(right_first + kLanes * b, first[b]);
    }
  }
};

template <int kRegs>
void matchRows(const SadKernelConfig& config, const BandSetup& s, const cv::Mat& left,
               const cv::Mat& right_padded, const cv::Mat& clipped, int row_begin, int row_end,
               cv::Mat& disparity16, cv::Mat& confidence) {
  const int width = s.width;
  const int count = s.count;
  const int half = s.half;
  const int window = s.window;
  const int offset = s.offset;
  const int cap = s.cap;
  const bool check_right = config.left_right_check;

  // Running column sums (width x D int16, rows 64-byte aligned by cv::Mat).
  cv::Mat column_sums(width, count, CV_16SC1, cv::Scalar(0));
  // Costs of one column, with a register of zeros either side: the decision
  // reads the costs one index beyond the winner unconditionally (used only
  // where it lies inside).
  alignas(64) int16_t scratch_buffer[kMaxDisparities + 2 * kLanes] = {};
  alignas(64) int16_t masked_buffer[kMaxDisparities + 2 * kLanes] = {};
  int16_t* const scratch = scratch_buffer + kLanes;
  int16_t* const masked = masked_buffer + kLanes;
  std::vector<uint32_t> texture_columns(width, 0);
  std::vector<int> energy(width, 0);
  std::vector<int16_t> right_min, right_first;
  cv::Mat row_costs;  // width x D costs of the current row, for the left-right check
  if (check_right) {
    right_min.resize(right_padded.cols + count);
    right_first.resize(right_padded.cols + count);
    row_costs =
        cv::Mat(width, count, CV_16SC1, cv::Scalar(0));  // read before written at the borders
  }
  std::vector<int16_t> best_ks(width, 0);  // for the left-right check
  // Per centre column, for decisionRow: winner (-1: none), its cost, and the
  // costs at the indices either side.
  std::vector<int32_t> candidates(width, -1), min_costs(width, 0), larger_costs(width, 0),
      smaller_costs(width, 0);

  // The band's first row: column sums from scratch.
  for (int r = row_begin - half; r <= row_begin + half; ++r) {
    const uint8_t* l = left.ptr<uint8_t>(r);
    const uint8_t* rp = right_padded.ptr<uint8_t>(r) + offset;
    const uint8_t* c = clipped.ptr<uint8_t>(r);
    for (int x = s.sad_begin; x < width; ++x)
      addRow<kRegs>(column_sums.ptr<int16_t>(x), l[x], rp + x);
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
    if (s.match_begin < s.full_end) {
      std::fill(candidates.begin() + s.match_begin, candidates.begin() + s.full_end, -1);
    }
    if (check_right) {
      std::fill(right_min.begin(), right_min.end(), kMaxCost);
      std::fill(right_first.begin(), right_first.end(), kNoColumn);
    }

    Reg sad[kRegs];
    for (int b = 0; b < kRegs; ++b) sad[b] = Lanes::zero();
    RightMinima<kRegs> right_minima;
    // Up to 64 disparities: decideWord; up to 128: decideTwoWords.
    constexpr bool kOneWord = kRegs * kLanes <= 64;
    constexpr bool kTwoWords = !kOneWord && kRegs * kLanes <= 128;
    const bool uniqueness_in_word = s.uniqueness_q16 > 0;
    const bool q_full = s.uniqueness_q16 > 0xffff;
    const Reg q_v = Lanes::set1(static_cast<int16_t>(s.uniqueness_q16 & 0xffff));
    for (int x = s.sad_begin; x < width; ++x) {
      int16_t* hs = column_sums.ptr<int16_t>(x);
      const bool full = x >= s.sad_begin + window;
      const int16_t* old = full ? column_sums.ptr<int16_t>(x - window) : nullptr;
      if (update) {
        if (full) {
          slideColumn<kRegs, true, true>(sad, hs, old, l_new[x], r_new + x, l_old[x], r_old + x);
        } else {
          slideColumn<kRegs, true, false>(sad, hs, old, l_new[x], r_new + x, l_old[x], r_old + x);
        }
      } else if (full) {
        slideColumn<kRegs, false, true>(sad, hs, old, 0, nullptr, 0, nullptr);
      } else {
        slideColumn<kRegs, false, false>(sad, hs, old, 0, nullptr, 0, nullptr);
      }
      if (x < s.sad_begin + window - 1) continue;
      const int xc = x - half;
      // This column's costs in memory: kept for the whole row when the
      // left-right check needs its neighbours' costs, else scratch.
      int16_t* costs = check_right ? row_costs.ptr<int16_t>(xc) : scratch;
      const bool decide_here =
          xc >= s.match_begin && xc < s.full_end && energy[xc] >= s.texture_threshold;
      if (check_right || decide_here) {
        for (int b = 0; b < kRegs; ++b) Lanes::store(costs + kLanes * b, sad[b]);
      }
      if (check_right) {
        right_minima.update(sad, Lanes::set1(static_cast<int16_t>(xc)),
                            right_min.data() + xc + offset, right_first.data() + xc + offset);
      }
      if (!decide_here) continue;

      // No branch on the outcome from here (see decisionRow): the winner, or
      // -1 when it is rejected, and the costs the fit needs are stored.
      int min_cost = 0;
      int best_k = 0;
      bool accepted = true;
      const int16_t* decision_costs = costs;
      if (xc < s.full_begin) {
        // Left border: only the disparities whose window fits in the right image.
        const int first_k = s.min_disparity + count - 1 - xc + half;
        Reg masked_sad[kRegs];
        const Reg first_v = Lanes::set1(static_cast<int16_t>(first_k));
        const Reg max_v = Lanes::set1(kMaxCost);
        Reg k_v = Lanes::iota();
        for (int b = 0; b < kRegs; ++b) {
          masked_sad[b] = Lanes::select(Lanes::greater(first_v, k_v), max_v, sad[b]);
          Lanes::store(masked + kLanes * b, masked_sad[b]);
          k_v = Lanes::add(k_v, Lanes::set1(kLanes));
        }
        if constexpr (kOneWord) {
          bool unique = true;
          best_k =
              decideWord<kRegs>(masked_sad, uniqueness_in_word, q_v, q_full, &min_cost, &unique);
          accepted = unique;
        } else if constexpr (kTwoWords) {
          bool unique = true;
          best_k = decideTwoWords<kRegs>(masked_sad, uniqueness_in_word, q_v, q_full, &min_cost,
                                         &unique);
          accepted = unique;
        } else {
          best_k = bestIndex<kRegs>(masked_sad, &min_cost);
          if (s.uniqueness_q16 > 0) {
            accepted = isUnique<kRegs>(masked_sad, best_k, uniquenessThreshold(s, min_cost));
          }
        }
        // A minimum on the cut-off is no minimum: the match may lie beyond it.
        accepted &= best_k != first_k;
        decision_costs = masked;
      } else if constexpr (kOneWord) {
        bool unique = true;
        best_k = decideWord<kRegs>(sad, uniqueness_in_word, q_v, q_full, &min_cost, &unique);
        accepted = unique;
      } else if constexpr (kTwoWords) {
        bool unique = true;
        best_k = decideTwoWords<kRegs>(sad, uniqueness_in_word, q_v, q_full, &min_cost, &unique);
        accepted = unique;
      } else {
        best_k = bestIndex<kRegs>(sad, &min_cost);
        if (s.uniqueness_q16 > 0) {
          accepted = isUnique<kRegs>(sad, best_k, uniquenessThreshold(s, min_cost));
        }
      }

      // best_k | 0 when accepted, | -1 (all ones) when not.
      candidates[xc] = best_k | (static_cast<int>(accepted) - 1);
      min_costs[xc] = min_cost;
      larger_costs[xc] = decision_costs[best_k - 1];
      smaller_costs[xc] = decision_costs[best_k + 1];
      best_ks[xc] = static_cast<int16_t>(best_k);
    }

    decisionRow(s, config.subpixel, candidates.data(), min_costs.data(), larger_costs.data(),
                smaller_costs.data(), s.match_begin, s.full_end, disparity_row);
    if (check_right) {
      right_minima.flush(right_min.data() + width - half + offset,
                         right_first.data() + width - half + offset);
    }
    // Upper register halves zeroed before baseline (SSE-encoded) code runs:
    // GCC omits the vzeroupper before a call to a local function when it keeps
    // registers live across it, and SSE code with dirty upper halves ran 2.5x
    // slower here (in leftRightCheck, and in StereoBM after our return).
    Lanes::cleanUpper();
    if (check_right) {
      leftRightCheck(config, s, row_costs, right_min, right_first, best_ks, disparity_row);
    }
  }
}

// The band on this path: the register count is a template argument, so that
// the costs of all disparities stay in registers.
void matchBand(const SadKernelConfig& config, const BandSetup& s, const cv::Mat& left,
               const cv::Mat& right_padded, const cv::Mat& clipped, int row_begin, int row_end,
               cv::Mat& disparity16, cv::Mat& confidence) {
  // count is a multiple of 16 (validated), so 16 / kLanes registers per 16
  // disparities; lanes wider than 16 need a multiple of their width (the
  // dispatcher sends other counts to a narrower path).
  constexpr int kSixteensPerReg = kLanes > 16 ? kLanes / 16 : 1;
  switch (s.count / 16) {
#define HDR_STEREO_SIXTEENS(n)                                                               \
  case n:                                                                                    \
    if constexpr (n % kSixteensPerReg == 0) {                                                \
      matchRows<n * 16 / kLanes>(config, s, left, right_padded, clipped, row_begin, row_end, \
                                 disparity16, confidence);                                   \
    } else {                                                                                 \
      CV_Error(cv::Error::StsBadArg, "num_disparities is no multiple of this path's lanes"); \
    }                                                                                        \
    break;
    HDR_STEREO_SIXTEENS(1)
    HDR_STEREO_SIXTEENS(2)
    HDR_STEREO_SIXTEENS(3)
    HDR_STEREO_SIXTEENS(4)
    HDR_STEREO_SIXTEENS(5)
    HDR_STEREO_SIXTEENS(6)
    HDR_STEREO_SIXTEENS(7)
    HDR_STEREO_SIXTEENS(8)
    HDR_STEREO_SIXTEENS(9)
    HDR_STEREO_SIXTEENS(10)
    HDR_STEREO_SIXTEENS(11)
    HDR_STEREO_SIXTEENS(12)
    HDR_STEREO_SIXTEENS(13)
    HDR_STEREO_SIXTEENS(14)
    HDR_STEREO_SIXTEENS(15)
    HDR_STEREO_SIXTEENS(16)
#undef HDR_STEREO_SIXTEENS
    default:
      CV_Error(cv::Error::StsBadArg, "num_disparities must be a multiple of 16 up to 256");
  }
}

#undef HDR_STEREO_INLINE
