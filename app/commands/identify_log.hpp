// Logged data for `cosmos identify --data LOG.csv`: reading, filtering, differentiation, and the
// checks that the log can identify the model's parameters.
//
// Format: comma-separated rows `t, q_1..q_n, τ_1..τ_n` or `t, q_1..q_n, q̇_1..q̇_n, τ_1..τ_n` (n
// the URDF's joints, in its joint order; SI units, [s], [rad] or [m], [N·m] or [N]); blank lines,
// lines starting with '#' and one header line (a first row that is not numeric) are skipped. Time
// must increase with uniform steps (within 1 %).
//
// Processing, in this order: q, the logged q̇ and τ are low-pass filtered forward and backward
// (zero phase) with a second-order Butterworth filter at `cutoff` [Hz] (bilinear transform, state
// started at the first sample; cutoff 0 disables it); q̇ (when not logged) is the central difference
// of q and q̈ the central difference of q̇, (x_{k+1} − x_{k−1}) / 2Δt; then the rows within
// 2 / cutoff seconds of either end (the filter's start-up; one row when unfiltered) are dropped.
#pragma once

#include <string>

#include "core/identification.hpp"

namespace cosmos {

struct LogOptions {
  double cutoff = 10.0;  ///< [Hz], 0 = no filtering; must be below half the sampling rate
};

/// The log's samples, filtered and differentiated as above. Throws LoadError naming the file, the
/// line and the reason: a row whose column count fits neither layout for the model's joints, a
/// value that is not a finite number, time not increasing or not uniform, a cutoff at or above
/// Nyquist.
IdentificationSamples loadIdentificationLog(const std::string& path, const Model& model,
                                            const LogOptions& options);

/// Throws LoadError(source, …) when the samples cannot identify `layout`: fewer torque equations
/// than parameters, or a joint that never moves (peak-to-peak below 1e-4 rad or m), named.
void checkSamplesIdentify(const IdentificationSamples& samples, const Model& model,
                          const RegressorLayout& layout, const std::string& source);

}  // namespace cosmos
