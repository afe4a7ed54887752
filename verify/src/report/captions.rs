//! What each plot shows and how to read it: the text of the results page
//! (`results/index.html`, moved here from `results/README.md`) and the
//! caption of each PNG, chosen by its file name.
//!
//! [`GUIDE`] is a small Markdown subset (`##` headings, paragraphs, `- `
//! lists, `code`, **bold**) that [`super::html`] renders.

/// How to read the results and every kind of plot (Markdown subset).
pub const GUIDE: &str = r#"Each scene writes `results/<scene>/report.json` and its PNG plots beside it.
The report's `plots` lists the PNG file names; `series` holds the numbers
behind every plot (the plot's input, so any figure can be redrawn or checked
without reading pixels). Everything is written atomically: a file is either
the previous complete version or the new complete version, never half-written.
Hidden files named `.…ipmc-tmp-…` can only be left by a run that was killed
(SIGKILL) mid-write; they are never read and can be deleted.

## Conventions shared by every plot

- **Log axes** have labelled ticks at decades (`10⁻⁶`), thinned to every 2nd,
  3rd, … decade when the range is wide (a range of 1e-16 … 1e3 gets about
  seven labels); light grid lines mark 2…9 × 10ᵏ when the range spans at
  most ~4 decades. An axis narrower than three decades is labelled at
  1, 2, 5 × 10ᵏ; one inside 0.01 … 1000 uses plain decimals.
- **Points a log axis cannot show** (≤ 0) and non-finite values are **not
  drawn**: the line is broken there and a grey note under the plot says how
  many points of which series were skipped. A plot with nothing to show
  says `no data: <reason>`. Nothing is silently clamped.
- **Colours** are the Okabe–Ito colour-blind-safe set; each series also has
  its own marker shape (circle, square, triangle, diamond, cross), so the
  plots read in greyscale.
- The legend goes in the first corner (upper right, upper left, lower
  right, lower left) that holds no data point; if all four are occupied
  the y range is extended upward to make room.
- Text is DejaVu Sans, bundled with the binary (no system font needed).

## Error map (heatmap)

A 2D slice of a field of errors, e.g. |φ_model − φ_FD| on the x–z plane at
y = W/2, or the y–z plane at x = 0.

- **Axes**: physical coordinates in the unit written in the label (`x [µm]`,
  `z [mm]`). Each grid point is drawn as one rectangle **at its physical
  position**: its edges are halfway to its neighbours, so the cells of a
  graded grid are thin near the electrodes and wide in the middle. The
  outermost cells stop at the first and last grid points, so the map covers
  exactly the sampled box (boundary cells are half-width).
- **Rug**: the short ticks along the **top** and **right** edges, outside the
  frame, are the grid points themselves. A dark band of ticks is a region of
  strong grading (often narrower than a pixel for the paper's 17 nm Debye
  layer).
- **Cells thinner than a pixel** (the graded cells at an electrode) are
  still drawn one pixel wide, and where several share a pixel the largest
  value is drawn on top, so a thin layer of large error stays visible as a
  bright line at the edge. A note under the plot counts such cells. A **zoomed
  map** (the plot's `x_window`/`y_window`) shows a window of x or y near
  the face with the same colour rules; its colour range and counts are
  taken over the cells shown.
- **Colour**: log10 of the value, viridis (dark purple = small, yellow =
  large). The colour bar on the right is the scale, labelled in decades.
  By default it spans the data's positive range but at most 16 decades below
  the maximum (double-precision round-off); smaller values are drawn in the
  bottom colour and counted in a note.
- **Grey cells** are values ≤ 0 — usually exact zeros, e.g. boundary nodes
  where the FD solution is set to the model's value. **Red cells** are NaN or
  ±inf. Both are counted under the colour bar (`≤ 0: n`, `NaN/inf: n`).
  In a verification run red cells mean a broken stage.

## Truncation vs accuracy (lines, log–log)

Error of the truncated series against the reference, against the number of
harmonics N, one line per norm (L2, L∞, …).

- A straight line on log–log means algebraic convergence, error ∝ N^(−p),
  with p the slope; a line that bends ever more steeply downward means
  exponential (spectral) convergence.
- A line that flattens has hit a floor: the reference's own error (FD grid),
  or round-off near 1e-15 relative.
- Points with error exactly 0 are not drawn (see the note).

## Observed order of accuracy (lines, log–log, reference slopes)

Error against grid spacing h (or time step dt), one line per scheme or norm,
with **grey dashed reference lines** of the declared orders, each anchored at
a data point and tagged `order p`. A method converging at its declared order
runs **parallel** to its reference line. The observed order between two
levels is log(e₁/e₂)/log(h₁/h₂); the number used by the checks is in the
report (`checks`), the plotted points are in `series`.

## Tip trajectories (lines, linear axes)

Tip deflection against time, one line per source (closed form Eqs 64–72,
shooting on Eq 63 driven by the model's moment, by the FD field's moment).
Solid and dashed lines distinguish sources; no markers, as the series are
long. Agreement shows as overlapping curves; a phase lag as a horizontal
shift; an amplitude error as a vertical scaling.

- Curves that differ by orders of magnitude are on **separate panels**, each
  with its own axis (`tip_trajectories.png`: one panel per moment;
  `coupling_tips_<input>.png`: one per coupling and 3D/1D engines). Inside a
  panel whose curves' peaks differ by more than 10×, each curve is divided
  by its peak, and the legend gives the peak in metres.
- What is undefined (a closed form refused at every time, a tip that is 0
  exactly) is a **note under the plot**, not a legend entry.

## Error vs wall time (Pareto)

Every method and setting of a scene on one log–log scatter: x is the wall
time of the run [s], y its error.

- One colour and marker per method; the text beside each point is its
  setting (harmonics `N=16`, grid `64³`, …).
- The solid line joins each method's **Pareto front**: the settings that no
  other setting of the same method beats in both time and error. Points off
  the front are drawn faded: some cheaper setting of that method is at least
  as accurate.
- Lower-left is better. Where two methods' fronts cross, the faster method
  changes with the accuracy asked for.
- Wall times depend on the machine and its load; compare methods within one
  plot, not across machines.

## Stability map

The amplification factor g per time step of each scheme applied to
ψ′ = −Kψ (the stiff decay in Eq 13), against K·dt on a log axis.

- **Upper panel**: |g| on a log axis. The black dashed line is |g| = 1; the
  pink region above it is unstable (errors grow every step). A stable
  scheme's curve stays at or below the line for every K·dt; explicit
  schemes cross it near K·dt ≈ 2.
- **Lower panel** (when shown): g itself, signed, on a linear axis from
  −1.15 to 1.15, with dashed lines at −1, 0 and 1. L-stable schemes
  (backward Euler, BDF2, TR-BDF2) go to **0** as K·dt → ∞: stiff modes are
  damped in one step. Crank–Nicolson goes to **−1**: it is stable, but a
  stiff mode flips sign every step without decaying (ringing). Points with
  |g| beyond the panel's range are clipped at its edge and counted in a
  note.
"#;

/// What a plot shows and how to read it, by its file name: the caption text
/// and the anchor of its section of [`GUIDE`]. Unknown names get a generic
/// caption (a stage that adds a plot kind should add its line here).
pub fn caption(file: &str) -> (&'static str, &'static str) {
    let stem = file.strip_suffix(".png").unwrap_or(file);
    let table: &[(&str, &str, &str)] = &[
        ("error_map_xz", "error-map-heatmap", "Error map on the x–z slice at mid-width: log10 |φ_model − φ_FD| in colour (viridis, yellow = large; colour bar in decades), each grid cell at its physical position, so graded cells at the electrodes are thin; ticks on the top and right edges are the grid nodes; grey cells are exact zeros, red cells NaN/inf."),
        ("error_map_yz", "error-map-heatmap", "Error map on the y–z slice nearest mid-thickness: log10 |φ_model − φ_FD| over the width and length (same colour rules as the x–z map). Uniform colour means the difference does not depend on y."),
        ("order", "observed-order-of-accuracy-lines-loglog-reference-slopes", "Observed order of accuracy: error against grid spacing h on log–log axes, one line per norm, with grey dashed reference slopes of the declared order. A method at its declared order runs parallel to its reference line; a flat line is a defect that does not shrink with the grid."),
        ("truncation", "truncation-vs-accuracy-lines-loglog", "Truncation vs accuracy: error of the truncated series against the reference, against the number of harmonics N (log–log). A straight line is algebraic convergence (slope = −order); a line that flattens has hit the reference's or round-off's floor."),
        ("tip_trajectories", "tip-trajectories-lines-linear-axes", "Tip trajectories: tip deflection against time, one panel per moment (the model's, with the scene's coupling; the printed Eq 52 — they differ by ~10⁴), one line per input; the paper's closed form Eqs 64–72 is a panel only where it is defined, else a note. Overlapping curves agree; a horizontal shift is a phase lag, a vertical scaling an amplitude error."),
        ("coupling_tips", "tip-trajectories-lines-linear-axes", "Tip trajectories of one input for both couplings (paper Eq 39; charge eigenstress σ = α0ρ): per coupling, the 3D linear engines (model, FD, exact) and the 1D engines (nonlinear PNP, its linear counterpart) on their own panels. The engines' lag behind the model is the charging the closed form lacks; the PNP/linear gap is the nonlinearity at the input's voltage."),
        ("tip_fd_vs_model", "tip-trajectories-lines-linear-axes", "Tip deflection from the physical FD field's moment (solid) and from the model's moment (dashed) against time, for each input. The gap mixes the electrode-profile difference with the double-layer charging the closed form lacks."),
        ("pareto", "error-vs-wall-time-pareto", "Error against wall time: every method and setting on one log–log scatter; the solid line joins each method's Pareto front, faded points are beaten in both time and error by another setting. Lower-left is better."),
        ("stability", "stability-map", "Stability map: the per-step amplification |g| (upper panel, log) and g (lower panel, signed) of each scheme against K·dt. Above |g| = 1 is unstable; L-stable schemes go to 0 as K·dt → ∞, Crank–Nicolson to −1 (ringing)."),
        ("beam_tolerance", "conventions-shared-by-every-plot", "Elastica tip error against the integrator's tolerance (log–log): the adaptive Dormand–Prince error should fall with the tolerance until round-off; the references are the exact circular arc and the elliptic-integral tip-load elastica."),
        ("bode_impedance_abs", "conventions-shared-by-every-plot", "Bode plot of |Z| against frequency (log–log) for each source (exact, discrete FD, model). The dashed vertical line is the charging corner 1/(2πR_bulk C); below it the cell is a capacitor (slope −1), above it a resistor (flat)."),
        ("bode_impedance_phase", "conventions-shared-by-every-plot", "Bode plot of arg Z [deg] against frequency: −90° is a pure capacitance (the closed form at every frequency), 0° a resistance; the exact and FD phases cross over at the charging corner."),
        ("bode_tip_abs", "conventions-shared-by-every-plot", "Tip amplitude per volt against frequency (log–log) for each source; a source whose tip is exactly 0 (Eq 39 coupling with uniform electrodes) is not drawn and the title says so."),
        ("bode_tip_phase", "conventions-shared-by-every-plot", "Tip phase against frequency: the closed form is in phase with V (0°), the charging sources lag by up to 90° above the corner."),
        ("identify_bode_abs", "conventions-shared-by-every-plot", "Identification: the measured |Z| (markers) against the fitted exact engine (line), log–log. A fit that follows the data within their scatter across the sweep; a systematic gap is a model the data reject."),
        ("identify_bode_phase", "conventions-shared-by-every-plot", "Identification: the measured arg Z (markers) against the fitted exact engine (line)."),
        ("identify_trace", "conventions-shared-by-every-plot", "Identification: a measured current or tip trace (markers) against the fitted exact engine (line), the same voltage samples driving both."),
        ("identify_residuals", "conventions-shared-by-every-plot", "Identification: normalised residuals (model − data)/σ per row, with the ±2 band. With the right noise about 95 % of the points lie inside it, without trend; a trend is a misfit of the model."),
        ("identify_ellipses", "conventions-shared-by-every-plot", "Identification: the 1σ and 2σ confidence ellipses (Mahalanobis distance 1 and 2 of the Gauss–Newton covariance of ln p) of each parameter pair, in percent of the estimates; the truth is marked when the scene knows it. A thin tilted ellipse is a pair the data fix only in combination."),
        ("linearisation_ratio", "conventions-shared-by-every-plot", "Nonlinear PNP over the linear model: the steady electrode charge ratio q_nonlinear/q_linear (and the moment ratio with α0) against V/(RT/F) on a log axis. 1 is the linear regime; the ratio falls well below 1 at the paper's 2.3 V ≈ 91 RT/F."),
        ("double_layer_charge", "conventions-shared-by-every-plot", "Steady electrode charge q against V/(RT/F) (log–log) for each double-layer model of the 1D PNP (dilute, Stern δ, Bikerman ν, both), with the dilute linear (Eq 12) charge dashed. The lines leave the linear one where the diffuse layer turns nonlinear; a Stern layer keeps the charge near its linear series value C_D/(1 + δ)."),
        ("double_layer_tau", "conventions-shared-by-every-plot", "Small-signal charging time τ(V_bias)/τ(0) against V_bias/(RT/F): the slowest pole of the 1D PNP linearised at its biased steady state, one line per model. At 0 it is the exact engine's pole; the fall with the bias is the bias-dependent impedance."),
        ("linearisation_step", "conventions-shared-by-every-plot", "Electrode charge against time (log t) after the voltage step (and for the sine): nonlinear PNP and the exact linear solution. The linear curve overshoots the nonlinear one where the linearisation is out of its range."),
    ];
    for (prefix, anchor, text) in table {
        if stem == *prefix || stem.starts_with(&format!("{prefix}_")) {
            return (text, anchor);
        }
    }
    (
        "A plot of this scene; the numbers behind it are in the report's `series` under the plot's name.",
        "conventions-shared-by-every-plot",
    )
}
