#pragma once
// The observatory model: where the telescope can point, how long a move from the current state to a target
// takes (the scheduler's feature f1, paper Table 2), and how long a visit lasts (REFERENCE.md section 3,
// faithful to rubin_scheduler's KinemModel so the two can be compared move for move).
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/observatory/params.hpp"

namespace fbsched::observatory {

// Why a target cannot be reached. Never encoded as a huge slew time.
enum class Unreachable : std::uint8_t {
  none = 0,
  altitude_low,     // below the mount's lower altitude limit
  altitude_high,    // above the upper limit (zenith avoidance)
  cable_wrap,       // no cumulative azimuth inside the cable-wrap limits
  band_not_loaded,  // the filter is not in the camera tonight
};
inline constexpr int kNumUnreachable = 5;
// A short name: "altitude_low", "altitude_high", "cable_wrap", "band_not_loaded" ("" for none).
const char* reason_name(Unreachable reason);

// No filter in the beam yet (the start of a night): the first visit's filter is put in without a filter
// change, so the first band of a night is the policy's choice among the loaded filters.
inline constexpr int kNoBand = -1;

struct TelescopeState {
  double alt_rad = 0.0;
  double az_rad = 0.0;     // in [0, 2 pi)
  double cumaz_rad = 0.0;  // cumulative azimuth (cable wrap)
  double rot_tel_rad = 0.0;
  int band = 0;  // kNoBand: none yet
  BandMask loaded = kAllBands;
};

struct Slew {
  Unreachable reason = Unreachable::none;
  bool reachable() const { return reason == Unreachable::none; }
  double slew_s = 0.0;  // NaN when unreachable
  // Components (s): the mount incl. settle and the readout overlap, dome, rotator, filter change, closed
  // loop.
  double telescope_s = 0.0, dome_s = 0.0, rotator_s = 0.0, filter_s = 0.0, closed_loop_s = 0.0;
  double cumaz_rad = 0.0;    // the cumulative azimuth at the target
  double rot_tel_rad = 0.0;  // the rotator angle at the target (folded into the limits)
};

// Slew times from one state to every cell for every band (the vectorised f1). slew_s[b][c] is NaN where
// reason[b][c] != none.
struct SlewMap {
  std::vector<std::uint8_t> cell_reason;  // per cell: none, altitude_low/high or cable_wrap
  std::vector<float> base_s;              // per cell: the move without any filter change (NaN: unreachable)
  std::vector<float> cumaz_rad;           // per cell: the cumulative azimuth the move ends at
  std::array<std::vector<float>, sky::kNumBands> slew_s;
  Unreachable reason(int band, int cell) const;
};

class Observatory {
 public:
  explicit Observatory(ObservatoryParams params);

  const ObservatoryParams& params() const { return params_; }

  // The telescope parked (REFERENCE.md section 3) with the given filters loaded and band in place.
  TelescopeState park(BandMask loaded, int band) const;

  // One move from `from` to the target (alt, az in radians; az any value, wrapped) in `band`. rot_tel_rad is
  // the requested rotator angle (folded into the limits); empty keeps the current one.
  Slew slew(const TelescopeState& from, double alt_rad, double az_rad, int band,
            std::optional<double> rot_tel_rad = std::nullopt) const;

  // The vectorised f1: moves from `from` to n targets (alt/az in radians, az in [0, 2 pi)) for every band,
  // with the rotator kept where it is. Bit-identical to slew() for each (target, band).
  void slew_map(const TelescopeState& from, const float* alt_rad, const float* az_rad, int n,
                SlewMap& out) const;
  // The per-cell part of slew_map(): base_s (NaN where unreachable), cumaz_rad and cell_reason of each
  // target.
  void cell_moves(const TelescopeState& from, const float* alt_rad, const float* az_rad, int n,
                  SlewMap& out) const;
  // What a band adds to a cell's move in slew_map(): the filter change, 0 for the band in the beam, NaN for a
  // band not loaded (slew_s[band][c] = base_s[c] + this).
  float band_add_s(const TelescopeState& from, int band) const {
    if (!has_band(from.loaded, band)) return std::numeric_limits<float>::quiet_NaN();
    return from.band != kNoBand && band != from.band ? filter_change_ : 0.0f;
  }

  // The state after the move `s` to the target, before the exposure.
  TelescopeState arrive(const TelescopeState& from, const Slew& s, double alt_rad, double az_rad,
                        int band) const;

  // Shutter-open time and total visit time of one visit in band (REFERENCE.md section 3:
  // exptime + nexp * shutter + (nexp - 1) * readout = 34 s for 2 x 15 s).
  double exposure_time_s(int band) const;
  double visit_time_s(int band) const;
  // A visit of nexp exposures of exposure_s each (a visit with an exposure of its own).
  double visit_time_s(double exposure_s, int nexp) const;

  // The filters to load for a night whose Moon illumination at sunset is illumination (0..1).
  BandMask filters_for_illumination(double illumination) const;

  // The rotator angle for a sky position angle rot_sky and parallactic angle pa (radians), folded by 180 deg
  // into the rotator limits (rotTelPos = pa - rotSkyPos, OpSim convention); rot_sky back from it.
  double rot_tel_for_sky(double rot_sky_rad, double pa_rad) const;
  static double rot_sky_for_tel(double rot_tel_rad, double pa_rad);

  // A one-line reason, with the limit that was hit (e.g. "altitude 12.0 deg below the 20.0 deg limit").
  std::string reason_text(Unreachable reason, double alt_rad, int band) const;

 private:
  ObservatoryParams params_;
  // The float constants of one move, copied to the stack in slew_map() so the compiler can see they do not
  // alias the output arrays (and vectorise the loop).
  struct Move {
    float telescope_s, dome_s, closed_loop_s, base_s, cumaz;
    std::uint8_t reason;
  };
  struct MoveKernel {
    JerkKernel alt, az;
    TrapezoidKernel dome_alt, dome_az;
    float alt_min = 0, alt_max = 0, cum_min = 0, cum_max = 0, cum_base = 0, settle = 0, readout = 0;
    float closed_loop = 0, closed_loop_dalt = 0, fov = 0, dome_settle = 0;
    float dome_alt_speed_inv = 0, dome_az_speed_inv = 0;
    float full_factor = 0, lax_factor = 1;  // dome model: 1 for the one in use
    bool equatorial = false;                // the mount's axes: Dec and HA at the site's latitude
    float sin_lat = 0, cos_lat = 1;
    Move move(float alt1, float az1, float cumaz1, float alt2, float az2) const;
    Move move_equatorial(float alt1, float az1, float alt2, float az2) const;
    Move finish(float d_axis1, float d_axis2, float dalt, float az1, float alt2, float az2, float cumaz,
                bool wrap_blocked) const;
  };
  MoveKernel k_;
  static void move_all(const MoveKernel& k, float alt1, float az1, float cum1, const float* alt_rad,
                       const float* az_rad, int n, float* base, float* cum, std::uint8_t* reason);
  JerkKernel rot_;
  float filter_change_ = 0;
};

}  // namespace fbsched::observatory
