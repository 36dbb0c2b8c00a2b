// `fbsched footprint`: the configured footprint's regions (area, cells, weights) and, with --out, its
// weights as a HEALPix map per band (FITS or CSV) that `footprint.map` reads back (issue 25).
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "commands.hpp"
#include "fbsched/io/footprint_map.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::app {
namespace {

struct FootprintArgs {
  std::string out;
  int nside = 0;
};

void run_footprint(const GlobalOptions& g, const FootprintArgs& a) {
  const io::Config config = setup::load_validated_config(g.config_path);
  const sky::SkyGrid configured = io::grid_from(config);
  int nside = a.nside > 0 ? a.nside : (configured.is_healpix() ? configured.nside() : 64);
  const sky::SkyGrid grid = sky::SkyGrid::healpix(nside);
  const sky::Footprint fp(grid, io::footprint_from(config));
  const double cell_deg2 = 4.0 * 180.0 * 180.0 / M_PI / grid.size();
  fmt::print("footprint on HEALPix nside {} ({} cells of {:.3f} deg2){}\n", nside, grid.size(), cell_deg2,
             fp.spec().map.nside ? fmt::format("; weights from the map {}", fp.spec().map.source) : "");
  const sky::BandNames names = io::band_names_from(config);
  fmt::print("{:<12} {:>8} {:>10}   weights {}\n", "region", "cells", "area deg2", names.list(" "));
  int in_any = 0;
  for (int r = 0; r < fp.num_regions(); ++r) {
    const int n = fp.num_cells_in(r);
    in_any += n;
    const auto& w = fp.region(r).weights;
    std::string ws;
    for (int b = 0; b < sky::kNumBands; ++b)
      if (names.present(b)) ws += fmt::format("{}{:g}", ws.empty() ? "" : " ", w[b]);
    fmt::print("{:<12} {:>8} {:>10.0f}   {}\n", fp.region(r).name, n, n * cell_deg2, ws);
  }
  fmt::print("{:<12} {:>8} {:>10.0f}\n", "(none)", grid.size() - in_any, (grid.size() - in_any) * cell_deg2);
  if (!a.out.empty()) {
    io::write_footprint_map(a.out, fp, grid, io::band_names_from(config));
    fmt::print("wrote {}\n", a.out);
  }
}

}  // namespace

void add_footprint_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<FootprintArgs>();
  CLI::App* cmd = app.add_subcommand(
      "footprint", "The footprint's regions and areas; --out writes its weights as a HEALPix map per band");
  cmd->add_option("--out", a->out,
                  "Write the weights per band as a HEALPix map: FITS (.fits) or CSV (hpid,u,g,r,i,z,y)");
  cmd->add_option("--nside", a->nside, "HEALPix nside of the table and the map (default: the grid's, or 64)")
      ->check(CLI::IsMember({1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024}));
  cmd->callback([&global, a] { run_footprint(global, *a); });
}

}  // namespace fbsched::app
