#pragma once
/// @file
/// The discrete wavelet transform with Daubechies filters (db1..db8), as PyWavelets computes it
/// (pywt.dwt / idwt / wavedec / waverec), which is also Matlab's wavedec/waverec with the same mode: the
/// paper's denoising (Dabove, Ghinamo, Lingua 2015: Daubechies 4 at level 7) and the tests' oracle (scripts/wavelet_oracle.py).
///
/// One level, filter length L (2N for dbN), input length n:
///   symmetric (half-sample: … x1 x0 | x0 … x(n−1) | x(n−1) x(n−2) …), output length ⌊(n + L − 1)/2⌋:
///     cA[k] = Σ_j h[j] · x̃[2k + 1 − j],  cD[k] = Σ_j g[j] · x̃[2k + 1 − j]
///   periodization (an odd n first repeats its last sample), output length ⌈n/2⌉:
///     cA[k] = Σ_j h[j] · x[(2k + L/2 − j) mod n']
/// with h = dec_lo (daubechies_filters.inc, generated from PyWavelets), g[k] = (−1)^(k+1) h[L−1−k], and the
/// reconstruction filters their reverses. Inverse (symmetric): the upsampled coefficients convolved with the
/// reconstruction filters, keeping the 2m − L + 2 central values; (periodization): the transpose of the
/// periodic analysis, 2m values. A multi-level decomposition keeps [cA_J, cD_J, …, cD_1] in one buffer, and
/// the reconstruction drops the extra sample an odd length leaves (as waverec does).
/// Never allocates: the caller passes the buffers (sizes from the *Length functions); never throws.

#include <array>
#include <cstddef>
#include <span>

namespace irbnav::core::dsp {

enum class ExtensionMode : unsigned char { kSymmetric, kPeriodization };

struct Wavelet {
  const char* name;
  std::size_t length;     ///< Taps (2N for dbN).
  const double* dec_lo;   ///< Decomposition low-pass, `length` taps.
};

/// "db1".."db8" ("haar" = db1); nullptr for another name.
const Wavelet* findWavelet(const char* name);
inline constexpr int kMaxLevels = 12;

/// Length of one level's approximation (= detail) for an input of n.
std::size_t dwtLength(std::size_t n, std::size_t filter_length, ExtensionMode mode);
/// Length of one level's reconstruction from m coefficients (before trimming to the next detail).
std::size_t idwtLength(std::size_t m, std::size_t filter_length, ExtensionMode mode);

/// One level. ca and cd must hold dwtLength(x.size()) values. False if they are too small or x is empty.
bool dwt(std::span<const double> x, const Wavelet& w, ExtensionMode mode, std::span<double> ca, std::span<double> cd);
/// One level's inverse into out (idwtLength values). False if sizes disagree.
bool idwt(std::span<const double> ca, std::span<const double> cd, const Wavelet& w, ExtensionMode mode,
          std::span<double> out);

/// The layout of a level-J decomposition of n samples: lengths[0] = |cA_J|, lengths[1] = |cD_J| … lengths[J] =
/// |cD_1|; total = their sum.
struct DecompositionLayout {
  int levels = 0;
  std::array<std::size_t, kMaxLevels + 1> lengths{};
  std::size_t total = 0;
  /// Offset of lengths[i]'s block in the coefficient buffer.
  std::size_t offset(int i) const;
};
DecompositionLayout decompositionLayout(std::size_t n, const Wavelet& w, ExtensionMode mode, int levels);

/// wavedec: coeffs must hold layout.total values, work at least n + L values. False on bad sizes/levels.
bool decompose(std::span<const double> x, const Wavelet& w, ExtensionMode mode, int levels, std::span<double> coeffs,
               std::span<double> work);
/// waverec, trimmed to out.size() (the original length n): work at least 2·(n + L) values.
bool reconstruct(std::span<const double> coeffs, const DecompositionLayout& layout, const Wavelet& w,
                 ExtensionMode mode, std::span<double> out, std::span<double> work);

/// The largest useful level (pywt.dwt_max_level): ⌊log2(n / (L − 1))⌋, 0 when n < L − 1.
int maxLevel(std::size_t n, std::size_t filter_length);

}  // namespace irbnav::core::dsp
