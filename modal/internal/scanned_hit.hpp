#pragma once
// assess_hit on statistics already gathered by the caller's own passes over the channels
// (estimate_frf scans each channel once while converting and windowing it). assess_hit gathers
// the same statistics itself and calls this, so both give the same report.
#include <Eigen/Core>

#include "modal/hit_quality.hpp"
#include "modal/internal/block_scan.hpp"

namespace redmill {

struct HitScans {
  const BlockExtrema* force = nullptr;         // of force_n
  const BlockExtrema* raw_force = nullptr;     // of record.force
  const BlockExtrema* raw_response = nullptr;  // of record.response
  double response_abs_max = 0.0;               // largest |response| (the windowed one)
};

HitQualityReport assess_scanned_hit(const ImpactRecord& record, const Eigen::VectorXd& force_n,
                                    const Eigen::Ref<const Eigen::VectorXd>& response,
                                    double median_peak_n, const HitQualityOptions& options,
                                    const HitScans& scans);

}  // namespace redmill
