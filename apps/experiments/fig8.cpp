#include "apps/experiments/fig8.hpp"

#include <algorithm>
#include <cmath>

#include "controller/transition_shaping.hpp"

namespace tauguard::experiments {

using controller::TransitionShape;
using controller::TransitionShaping;

namespace {
/// Central finite difference of N_des (independent of nullSpaceGainSlope).
double fdSlope(const TransitionShaping& s, double z, double h) {
  return (controller::nullSpaceGain(s, z + h) - controller::nullSpaceGain(s, z - h)) / (2 * h);
}
}  // namespace

Fig8Data computeFig8(double z1, const std::vector<double>& N_prime, int grid) {
  Fig8Data data;
  for (const double Np : N_prime) {
    Fig8Shape f;
    f.N_prime_max = Np;
    const TransitionShaping s = controller::shapingFromMaxSlope(TransitionShape::Cubic, z1, Np);
    f.z1 = s.z1;
    f.z2 = s.z2;
    f.interval = s.z2 - s.z1;
    const double h = 1e-7;
    // The maximum slope over [z1 - 0.1, z2 + 0.1] from finite differences of N_des itself.
    const double lo = s.z1 - 0.1, hi = s.z2 + 0.1;
    const int n = std::max(1000, static_cast<int>((hi - lo) * grid));
    for (int k = 0; k <= n; ++k) {
      const double z = lo + (hi - lo) * k / n;
      const double g = fdSlope(s, z, h);
      if (g > f.max_slope) {
        f.max_slope = g;
        f.z_at_max_slope = z;
      }
    }
    // C^1 at both ends: one-sided differences (step e) from inside and from outside the interval.
    const double e = 1e-6;
    f.slope_at_z1 =
        (controller::nullSpaceGain(s, s.z1 + e) - controller::nullSpaceGain(s, s.z1)) / e;
    f.slope_at_z2 =
        (controller::nullSpaceGain(s, s.z2) - controller::nullSpaceGain(s, s.z2 - e)) / e;
    f.slope_below_z1 =
        (controller::nullSpaceGain(s, s.z1) - controller::nullSpaceGain(s, s.z1 - e)) / e;
    f.slope_above_z2 =
        (controller::nullSpaceGain(s, s.z2 + e) - controller::nullSpaceGain(s, s.z2)) / e;
    f.value_jump_z1 = std::abs(controller::nullSpaceGain(s, s.z1 + 1e-9) -
                               controller::nullSpaceGain(s, s.z1 - 1e-9));
    f.value_jump_z2 = std::abs(controller::nullSpaceGain(s, s.z2 + 1e-9) -
                               controller::nullSpaceGain(s, s.z2 - 1e-9));
    const TransitionShaping a = controller::shapingFromMaxSlope(TransitionShape::Affine, z1, Np);
    f.affine_interval = a.z2 - a.z1;
    f.affine_slope_jump =
        std::abs((controller::nullSpaceGain(a, a.z1 + e) - controller::nullSpaceGain(a, a.z1)) / e -
                 (controller::nullSpaceGain(a, a.z1) - controller::nullSpaceGain(a, a.z1 - e)) / e);
    data.shapes.push_back(f);
  }
  return data;
}

ExperimentResult runFig8(const OutputOptions& out) {
  ExperimentResult r;
  r.name = "fig8";
  r.title =
      "Fig. 8: transition shaping N_des(z), dN/dz for N'max = 2, 5, 20, z1 = 0.2 (Sec. III-D, "
      "Table II)";
  r.mode = "pure";
  const Fig8Data d = computeFig8();
  for (const auto& f : d.shapes) {
    const std::string k = "Nmax_" + fmt(f.N_prime_max, 3);
    r.metric(k + ".max_slope", f.max_slope, "1/z", "= N'max = " + fmt(f.N_prime_max, 3));
    r.metric(k + ".interval", f.interval, "z", "1.5/N'max = " + fmt(1.5 / f.N_prime_max, 4));
    r.metric(k + ".z2", f.z2, "z");
    r.metric(k + ".slope_at_z1", f.slope_at_z1, "1/z", "0 (C^1)");
    r.metric(k + ".slope_at_z2", f.slope_at_z2, "1/z", "0 (C^1)");
    r.metric(k + ".affine_interval_ratio", f.affine_interval / f.interval, "", "2/3");
    r.metric(k + ".affine_slope_jump_at_z1", f.affine_slope_jump, "1/z", "affine: C^0 only");
    const double tol = 1e-4 * f.N_prime_max;
    r.check(k + ": max slope = N'max", std::abs(f.max_slope - f.N_prime_max) <= tol,
            "max dN/dz " + fmt(f.max_slope, 7) + " at z = " + fmt(f.z_at_max_slope, 5) +
                " (middle " + fmt(0.5 * (f.z1 + f.z2), 5) + ")");
    r.check(k + ": interval = 1.5/N'max", std::abs(f.interval - 1.5 / f.N_prime_max) <= 1e-12,
            "z2 - z1 = " + fmt(f.interval, 9));
    const double c1 = 1e-4 * f.N_prime_max;
    r.check(k + ": C^1 at z1 and z2",
            f.value_jump_z1 < 1e-6 && f.value_jump_z2 < 1e-6 && std::abs(f.slope_at_z1) < c1 &&
                std::abs(f.slope_at_z2) < c1 && std::abs(f.slope_below_z1) < c1 &&
                std::abs(f.slope_above_z2) < c1,
            "one-sided slopes " + fmt(f.slope_below_z1, 2) + "|" + fmt(f.slope_at_z1, 2) +
                " at z1, " + fmt(f.slope_at_z2, 2) + "|" + fmt(f.slope_above_z2, 2) + " at z2");
    r.check(k + ": affine interval = 2/3 of the cubic's",
            std::abs(f.affine_interval / f.interval - 2.0 / 3.0) <= 1e-12,
            "ratio " + fmt(f.affine_interval / f.interval, 9));
  }
  r.discussion =
      "The cubic (38) with the constraints of Table II is g = 3s² − 2s³, s = (z − z1)/(z2 − z1); "
      "its slope peaks at the middle "
      "with 1.5/(z2 − z1), so z2 = z1 + 1.5/N'max: 0.95, 0.5 and 0.275 for N'max = 2, 5, 20 (the "
      "paper's Fig. 8 shows the same "
      "three widths). The maximum slope is measured by finite differences of N_des on a grid, "
      "independently of the library's "
      "slope function. The affine shape reaches the same N'max on 2/3 of the interval but its "
      "slope jumps from 0 to N'max at "
      "both ends (only C⁰), which is the paper's argument for the cubic.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"z"};
    for (const auto& f : d.shapes) {
      const std::string k = fmt(f.N_prime_max, 3);
      for (const char* c : {"N_", "a_", "dN_", "Naff_", "dNaff_"})
        t.columns.push_back(std::string(c) + k);
    }
    for (int i = 0; i <= 1200; ++i) {
      const double z = i * 0.001;
      std::vector<double> row{z};
      for (const auto& f : d.shapes) {
        const TransitionShaping s =
            controller::shapingFromMaxSlope(TransitionShape::Cubic, 0.2, f.N_prime_max);
        const TransitionShaping a =
            controller::shapingFromMaxSlope(TransitionShape::Affine, 0.2, f.N_prime_max);
        row.insert(row.end(),
                   {controller::nullSpaceGain(s, z), controller::activation(s, z),
                    controller::nullSpaceGainSlope(s, z), controller::nullSpaceGain(a, z),
                    controller::nullSpaceGainSlope(a, z)});
      }
      t.add(row);
    }
    writeTable(out, "fig8.csv", t, r);
    std::string g = gnuplotHeader(1000, 800);
    g += "set output 'fig8.png'\nset multiplot layout 2,1 title \"Fig. 8: transition shaping, z1 = "
         "0.2 (solid: cubic (38), dashed: affine)\"\n"
         "set xrange [0:1.2]\nset ylabel 'N_{des}(z)'\nset yrange [-0.05:1.05]\n"
         "plot 'fig8.csv' u 1:2 w l lw 2 lc 1 t \"N'_{max}=2\", '' u 1:7 w l lw 2 lc 2 t "
         "\"N'_{max}=5\", '' u 1:12 w l lw 2 lc 3 t \"N'_{max}=20\","
         " '' u 1:5 w l dt 2 lc 1 notitle, '' u 1:10 w l dt 2 lc 2 notitle, '' u 1:15 w l dt 2 lc "
         "3 notitle\n"
         "set ylabel 'dN_{des}/dz'\nset xlabel 'z'\nset yrange [-1:22]\n"
         "plot 'fig8.csv' u 1:4 w l lw 2 lc 1 t \"N'_{max}=2\", '' u 1:9 w l lw 2 lc 2 t "
         "\"N'_{max}=5\", '' u 1:14 w l lw 2 lc 3 t \"N'_{max}=20\","
         " '' u 1:6 w l dt 2 lc 1 notitle, '' u 1:11 w l dt 2 lc 2 notitle, '' u 1:16 w l dt 2 lc "
         "3 notitle\nunset multiplot\n";
    plot(out, "fig8", g, {"fig8.png"}, r);
  }
  return r;
}

}  // namespace tauguard::experiments
