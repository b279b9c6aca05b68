// GiNaC re-derivations of the vertical stance (thesis ch. 4.2 / 5.1): the quartic after a flight (4.9)–(4.15),
// the walk-to-run stance of Table 5.2 (5.12), (5.13) and the run-to-walk stance (5.14). The error measures are
// defined at the top of symbolic.cpp.
#include <cmath>
#include "symbolic_internal.h"

#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace walkrun::symbolic_internal {

namespace {

// ---------------------------------------------------------------- ch. 4.2 / 5.1: vertical stance

/// The vertical quartic with four linear conditions and the apex target (4.9)–(4.15), Table 5.2 stance 1.
struct VerticalDerivation {
  symbol T{"T"}, g{"g"}, z{"z"}, vz{"vz"}, az{"az"}, za{"za"}, q{"q"};
  std::vector<ex> particular, nullspace;  ///< p_z,0 and r_z (r_z,5 = 1)
  ex root_low;    ///< the smaller root of the apex quadratic a₂p̃² + a₁p̃ + a₀ = 0: (−a₁ − √(a₁² − 4a₂a₀))/(2a₂)
  ex root_scale;  ///< (|a₁| + √(a₁² − 4a₂a₀))/(2a₂): the size of the two terms of that root
  ex lowest_apex;                         ///< the target where the two roots meet (zero discriminant)

  VerticalDerivation() {
    const symbol t("t");
    const std::vector<symbol> p = symbols("p", 5);
    const ex zt = polynomial(p, t);
    // (4.9)/Table 5.2: z(0) = z_TD, ż(0) = ż_TD, z̈(0) = z̈_TD (−g after a flight), z̈(T) = −g.
    const std::vector<ex> cond = {zt.subs(t == 0), zt.diff(t).subs(t == 0), zt.diff(t, 2).subs(t == 0),
                                  zt.diff(t, 2).subs(t == T)};
    const matrix B = jacobian(cond, p);
    const matrix rhs(4, 1, lst{z, vz, az, -g});
    // (4.12): the minimum-norm solution Bᵀλ with B Bᵀ λ = b.
    const matrix p0 = B.transpose().mul(B.mul(B.transpose()).inverse()).mul(rhs);
    for (unsigned k = 0; k < 5; ++k) particular.push_back(p0(k, 0).normal());
    // (4.13): B r = 0 with the last entry 1.
    const std::vector<symbol> r = symbols("r", 4);
    lst eq;
    for (unsigned i = 0; i < 4; ++i) {
      ex row = B(i, 4);
      for (unsigned k = 0; k < 4; ++k) row += B(i, k) * r[k];
      eq.append(row == 0);
    }
    const exmap rn = solve(eq, lst{r[0], r[1], r[2], r[3]});
    for (unsigned k = 0; k < 4; ++k) nullspace.push_back(r[k].subs(rn));
    nullspace.push_back(1);
    // (4.14)/(4.11): takeoff state of p_z,0 + r_z p̃ and the apex condition, a quadratic in p̃.
    ex zq = 0;
    for (int k = 0; k < 5; ++k) zq += (particular[k] + nullspace[k] * q) * gi::pow(t, k);
    const ex z_to = zq.subs(t == T), vz_to = zq.diff(t).subs(t == T);
    const ex quadratic = ((z_to + vz_to * vz_to / (2 * g) - za) * 2 * g).expand();
    if (quadratic.degree(q) != 2) throw std::logic_error("symbolic: expected the apex condition quadratic in p~");
    const ex a2 = quadratic.coeff(q, 2).normal(), a1 = quadratic.coeff(q, 1).normal(), a0 = quadratic.coeff(q, 0);
    const ex disc = (a1 * a1 - 4 * a2 * a0).normal();
    root_low = (-a1 - gi::sqrt(disc)) / (2 * a2);  // a₂ = ż_r²(T) = 4T⁶ > 0: the smaller root
    root_scale = (gi::abs(a1) + gi::sqrt(disc)) / (2 * a2);
    lowest_apex = za.subs(solve(lst{disc == 0}, lst{za})).normal();
  }
};

/// Compares one vertical_stance() result with the derivation. A sample whose derived stance pulls (z̈ + g < 0
/// somewhere) or takes off falling (ż_TO ≤ 0), which the library rejects by design, is skipped (not counted; the
/// caller draws again).
void compare_vertical(Recorder& r, const VerticalDerivation& d, const SymbolicTargets& tg, double z, double vz,
                      double az, double T, double za, double g) {
  const exmap at = {{d.T, exact(T)}, {d.g, exact(g)}, {d.z, exact(z)}, {d.vz, exact(vz)}, {d.az, exact(az)},
                    {d.za, exact(za)}};
  std::vector<double> p0(5), rz(5), coeff(5);
  // walkrun documents the −Γ root of (4.15)/(5.13); it is the smaller root of the apex quadratic.
  const double root = value(d.root_low, at);
  for (int k = 0; k < 5; ++k) {
    p0[k] = value(d.particular[k], at);
    rz[k] = value(d.nullspace[k], at);
    coeff[k] = value((d.particular[k] + d.nullspace[k] * d.root_low), at);
  }
  // Pushing throughout (the 1e-12 m/s² margin covers the rounding of the exact zeros at the ballistic ends), and
  // a rising takeoff ż(T) = Σ k p_k T^{k−1} > 0 (a flight follows every such stance): the library rejects the
  // others by design. Takeoffs within 1e-9 m/s of level are skipped too: the rounding of the derived coefficients
  // (≈ 1e-14 relative of O(10) terms) could put them on either side of 0.
  double vz_to = 0.0;
  for (int k = 1; k < 5; ++k) vz_to += k * coeff[k] * std::pow(T, k - 1);
  if (min_force_per_mass(coeff, T, g) < -1e-12 || vz_to < 1e-9) {
    r.skip();
    return;
  }
  const std::string where = " at z=" + num(z) + ", vz=" + num(vz) + ", az=" + num(az) + ", T=" + num(T) +
                            ", z_apex=" + num(za) + ", g=" + num(g);
  VerticalStance lib;
  try {
    lib = tg.vertical_stance(z, vz, az, T, za, g);
  } catch (const PlanningError& e) {
    r.record(std::numeric_limits<double>::infinity(), std::string("rejected a pushing stance") + where + ": " + e.what());
    r.sample();
    return;
  }
  // Just below the lowest reachable apex (zero discriminant) the library must refuse, naming that apex.
  const double lowest = value(d.lowest_apex, at);
  try {
    (void)tg.vertical_stance(z, vz, az, T, lowest - 1e-6, g);
    r.record(std::numeric_limits<double>::infinity(), "accepted a target 1e-6 m below the lowest apex" + where);
  } catch (const PlanningError& e) {
    const std::string message = e.what(), key = "at least ";
    const std::size_t pos = message.find(key);
    if (pos == std::string::npos)
      r.record(std::numeric_limits<double>::infinity(), "no lowest apex in \"" + message + "\"" + where);
    else
      r.record(weight_error(std::strtod(message.c_str() + pos + key.size(), nullptr), lowest),
               "lowest apex (message)" + where);
  }
  r.record(coefficient_error(lib.particular, p0, T), "particular p_z,0" + where);
  r.record(coefficient_error(lib.nullspace, rz, T), "nullspace r_z" + where);
  r.record(scalar_error(lib.multiplier, root, value(d.root_scale, at)), "multiplier p~" + where);
  r.record(coefficient_error(lib.coefficients, coeff, T), "coefficients p_z" + where);
  r.sample();
}

}  // namespace

SymbolicCheck check_vertical_flight(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vertical_stance_flight", "(4.9), (4.11)-(4.15)");
  const VerticalDerivation d;
  const ex lowest = d.lowest_apex;
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const double T = s.in(0.05, 0.4), g = s.in(9.7, 9.9), z = s.in(0.7, 1.1), vz = s.in(-1.0, 0.3);
    const double az = -g;  // touchdown after a flight: (4.9)
    const double za = value(lowest, {{d.T, exact(T)}, {d.g, exact(g)}, {d.z, exact(z)}, {d.vz, exact(vz)},
                                     {d.az, exact(az)}}) + s.in(0.005, 0.25);
    compare_vertical(r, d, tg, z, vz, az, T, za, g);
  }
  return r.result();
}

SymbolicCheck check_vertical_walk_to_run(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vertical_stance_walk_to_run", "(5.12), (5.13), Table 5.2 stance 1");
  const VerticalDerivation d;
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const double T = s.in(0.05, 0.4), g = s.in(9.7, 9.9), z = s.in(0.7, 1.1), vz = s.in(-0.5, 0.5);
    const double az = s.in(-0.5 * g, 0.5 * g);  // (5.5): the walking CoM's vertical acceleration
    const double za = value(d.lowest_apex, {{d.T, exact(T)}, {d.g, exact(g)}, {d.z, exact(z)}, {d.vz, exact(vz)},
                                            {d.az, exact(az)}}) + s.in(0.005, 0.25);
    compare_vertical(r, d, tg, z, vz, az, T, za, g);
  }
  return r.result();
}

SymbolicCheck check_vertical_run_to_walk(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vertical_stance_run_to_walk", "(5.3), (5.6), (5.14), Table 5.2 stance N");
  const symbol T("T"), b("b"), g("g"), z("z"), vz("vz"), v("v"), xi("xi"), t("t");
  const std::vector<symbol> p = symbols("p", 5);
  const ex zt = polynomial(p, t);
  // Touchdown after a flight: z(0) = z_TD, ż(0) = ż_TD, z̈(0) = −g. Takeoff into walking: the VRP of the walk,
  // z̈ = (z − v)/b² ((3.6) with F = mz̈), i.e. v = z − b²z̈ (5.6); its DCM ξ = z + bż (3.1), (5.3).
  const ex zT = zt.subs(t == T), vzT = zt.diff(t).subs(t == T), azT = zt.diff(t, 2).subs(t == T);
  const std::vector<ex> cond = {zt.subs(t == 0), zt.diff(t).subs(t == 0), zt.diff(t, 2).subs(t == 0),
                                zT - b * b * azT, zT + b * vzT};
  const std::vector<ex> target = {z, vz, -g, v, xi};
  const matrix B = jacobian(cond, p);
  lst eq;
  for (std::size_t i = 0; i < cond.size(); ++i) eq.append(cond[i] == target[i]);
  const exmap sol = solve(eq, lst{p[0], p[1], p[2], p[3], p[4]});
  std::vector<ex> coeff;
  for (const symbol& pk : p) coeff.push_back(pk.subs(sol).normal());
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const double Ts = s.in(0.05, 0.4), bs = s.in(0.25, 0.35), gs = s.in(9.7, 9.9), zs = s.in(0.7, 1.1),
                 vzs = s.in(-1.0, 0.2);
    // Draw a pushing stance first — z̈ + g = t(k₀ + k₁t) with k₀ ≥ 0 and k₀ + k₁T ≥ 0 — and take the walking
    // VRP and DCM it reaches at takeoff as the inputs (every input of (5.14) is then a plausible one).
    // k₀ ≤ 4g/T, kT ≤ 2g/T: −g ≤ z̈(T) ≤ g into the walk, and the stance may brake or relaunch.
    const double k0 = s.in(0.0, 4.0 * gs / Ts), kT = s.in(0.0, 2.0 * gs / Ts);
    const double p3 = k0 / 6.0, p4 = (kT - k0) / (12.0 * Ts);
    const double zTs = zs + vzs * Ts - 0.5 * gs * Ts * Ts + p3 * Ts * Ts * Ts + p4 * Ts * Ts * Ts * Ts;
    const double vzTs = vzs - gs * Ts + 3.0 * p3 * Ts * Ts + 4.0 * p4 * Ts * Ts * Ts;
    const double azTs = -gs + 6.0 * p3 * Ts + 12.0 * p4 * Ts * Ts;
    const double vs = zTs - bs * bs * azTs, xis = zTs + bs * vzTs;
    const exmap at = {{T, exact(Ts)}, {b, exact(bs)}, {g, exact(gs)}, {z, exact(zs)},
                      {vz, exact(vzs)}, {v, exact(vs)}, {xi, exact(xis)}};
    std::vector<double> ref(5);
    for (int k = 0; k < 5; ++k) ref[k] = value(coeff[k], at);
    if (min_force_per_mass(ref, Ts, gs) < -1e-12) {  // rounding of vs, xis at a zero-force end
      r.skip();
      continue;
    }
    const std::string where = " at z=" + num(zs) + ", vz=" + num(vzs) + ", T=" + num(Ts) + ", v=" + num(vs) +
                              ", xi=" + num(xis) + ", b=" + num(bs) + ", g=" + num(gs);
    const Eigen::Matrix<double, 5, 5> rows = tg.run_to_walk_rows(Ts, bs);
    for (unsigned i = 0; i < 5; ++i) {
      std::vector<double> row(5);
      for (unsigned k = 0; k < 5; ++k) row[k] = value(B(i, k), at);
      r.record(row_error(rows.row(i).transpose(), row, Ts), "row " + std::to_string(i + 1) + " of B_z,N" + where);
    }
    try {
      const VerticalStance lib = tg.vertical_stance_to_walk(zs, vzs, Ts, vs, xis, bs, gs);
      r.record(coefficient_error(lib.coefficients, ref, Ts), "coefficients p_z,N" + where);
    } catch (const PlanningError& e) {
      r.record(std::numeric_limits<double>::infinity(), std::string("rejected a pushing stance") + where + ": " + e.what());
    }
    r.sample();
  }
  return r.result();
}

}  // namespace walkrun::symbolic_internal
