"""``papilio demo --out DIR``: controlled free flight of Parantica sita B, the open loop beside it.

The controlled demo (when ``cases/yokoyama2013_controlled.toml`` and its gains file are there):
the shipped free-wake periodic orbit of individual B (``cases/yokoyama2013_periodic_free_wake.
toml``: vortex lattice, 4 x 8 panels per wing, the free wake kept two periods; flown from its
saved state, wake included: no trim at demo time) perturbed by ``theta_t + 0.05 rad`` at the
start, flown ``DEMO_CONTROLLED_FLAPS`` flaps under the sampled-data LQR of Senda et al. 2012 §6
(:mod:`papilio.control`, sampled twice per period, gains shipped beside the case), and the same
start flown without control (:class:`ControlComparison`). Writes what ``papilio run`` writes
for the controlled flight plus ``DIR/open_loop/results.nc`` and ``DIR/with_without_control.png``
(Senda et al. 2012 Fig. 13: x, z, theta_t with and without control); the summary says how far
theta_t stayed from the orbit at the sampling instants, with and without control.

Without the controlled case (an installation without the cases folder): Yokoyama et al.
2013 Sec. IV, two prescribed flaps (thorax on the documented default trajectory, the
wake building up), release at the start of a downstroke (``tau_cont1 = 0``), five free flaps,
AB2 at the aerodynamic step. Vortex lattice with the free (rolling-up) wake, 4 x 8 panels per
wing, 80 steps per flap, wake kept 2 flaps. The free butterfly is longitudinally unstable
(Yokoyama et al. 2013); if it tumbles beyond the divergence limits the demo keeps the results
up to then and says so (exit code 0).

Both write ``DIR/results.nc``, checkpoint, VTK frames in ``DIR/vtk/``, figures with the 3D
view of wings and wake, ``DIR/summary.json`` and the demo's extras (:class:`DemoExtras`): an
animation of the last flap (``DIR/flap.mp4``, a GIF if ffmpeg is unusable), the flow on a
plane through the left wing at the end with its Q-criterion (``DIR/flow_plane.vti`` +
``.png``) and a smoke wire of passive tracers released upstream from the release on
(``DIR/tracers.vtp`` + ``DIR/figures/tracers.png``), and prints the summary. Figures go to
``DIR/figures/`` as with ``papilio run`` and ``papilio plot``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import deque
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

#: The controlled demo's case, flaps and start perturbation [rad] (module docstring).
DEMO_CONTROLLED_CASE = "yokoyama2013_controlled"
DEMO_CONTROLLED_FLAPS = 10
DEMO_THETA_PERTURBATION = 0.05
#: The uncontrolled demo's settings (see the module docstring).
DEMO_CASE = "yokoyama2013_free_flight"
DEMO_FLAPS = 5
DEMO_STEPS_PER_FLAP = 80
DEMO_PANELS = (4, 8)


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``demo`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The program's subcommand parsers.
    """
    p = subparsers.add_parser(
        "demo", help="controlled free flight of Parantica sita B, the open loop beside it")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--flaps", type=int, default=None,
                   help=f"free flaps (default {DEMO_CONTROLLED_FLAPS} controlled, "
                        f"{DEMO_FLAPS} without the controlled case)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an earlier demo's files in DIR (removed first)")
    p.set_defaults(handler=main)


def demo_case(flaps: int = DEMO_FLAPS):  # noqa: ANN201 - papilio.io.case.Case
    """The demo's case: the Yokoyama et al. 2013 free-flight case file with the demo's settings.

    Parameters
    ----------
    flaps : int
        Number of free flaps.

    Returns
    -------
    papilio.io.case.Case
        The validated case.
    """
    from papilio.io.case import load_case

    path = Path(__file__).resolve().parents[3] / "cases" / f"{DEMO_CASE}.toml"
    if path.exists():
        case = load_case(path)
    else:  # installed without the cases folder: the same case in memory
        from papilio.io.case import case_from_mapping

        case = case_from_mapping({
            "name": DEMO_CASE, "mode": "free_flight",
            "animal": {"preset": "parantica_sita_b"},
            "flow": {"speed_m_s": 1.6, "density_kg_m3": 1.184},
            "thorax": {"trajectory": "yokoyama2013_default", "pitch_deg": 20.0},
            "free_flight": {"prescribed_flaps": 2},
        })
    nc, ns = DEMO_PANELS
    case = replace(case, name="demo_" + case.name,
                   aerodynamics=replace(case.aerodynamics, model="vlm", wake="free",
                                        n_chord=nc, n_span=ns, max_wake_age_periods=2.0))
    return case.with_time(steps_per_flap=DEMO_STEPS_PER_FLAP).with_flaps(flaps)


class DemoExtras:
    """The demo's animation, flow plane and smoke wire (see the module docstring).

    Parameters
    ----------
    frame_every
        One animation frame every this many steps (the last flap's frames are kept).
    tracer_points
        Tracers per release of the smoke wire.
    tracer_every
        The tracers move every this many steps (Heun's RK2 through the model states).
    plane_shape
        Points of the flow plane along lab x and y.
    """

    def __init__(self, frame_every: int = 5, tracer_points: int = 12, tracer_every: int = 2,
                 plane_shape: tuple[int, int] = (56, 40)) -> None:
        self.frame_every = int(frame_every)
        self.tracer_every = int(tracer_every)
        self.tracer_points = int(tracer_points)
        self.plane_shape = plane_shape
        self.frames: deque[Any] = deque()
        self.tracers: Any = None
        self.active = False
        #: what :func:`papilio.commands.run.execute` adds to the summary: ``demo_extras_s``,
        #: the wall time [s] of the extras (hooks during the run + writing at the end).
        self.summary: dict[str, float] = {"demo_extras_s": 0.0}

    def _timed(self, fn: Any) -> Any:
        def hook(loop: Any) -> None:
            start = time.perf_counter()
            fn()
            self.summary["demo_extras_s"] += time.perf_counter() - start
        return hook

    def install(self, sim: Any) -> None:
        """Hooks: a snapshot every ``frame_every`` steps, the tracers every ``tracer_every``.

        Parameters
        ----------
        sim : papilio.simulate.Simulation
            The simulation about to run (its loop gets the hooks).
        """
        from papilio.commands.run import is_vortex_lattice

        if not is_vortex_lattice(sim.aero):
            return
        self.active = True
        self.frames = deque(maxlen=sim.case.time.steps_per_flap // self.frame_every + 1)
        sim.loop.add_hook(self._timed(lambda: self._snapshot(sim)), every=self.frame_every)
        sim.loop.add_hook(self._timed(lambda: self._tracers(sim)), every=self.tracer_every)

    def _snapshot(self, sim: Any) -> None:
        from papilio.commands.run import model_snapshot

        self.frames.append(model_snapshot(sim))

    def _tracers(self, sim: Any) -> None:
        from papilio.analysis.flowfield import TracerLine

        loop, aero, period = sim.loop, sim.aero, sim.case.period
        if self.tracers is None:
            if loop.t < -1e-9 * period:  # from the release (t = 0) on
                return
            left = np.asarray(aero.placed_panel_nodes()[0]).reshape(-1, 3)
            lo, hi = left.min(axis=0), left.max(axis=0)
            x0 = lo[0] - 0.5 * (hi[0] - lo[0]) - 0.01  # upstream of the wings (air: +x)
            zc = float(np.mean(left[:, 2]))
            yc, h = float(np.mean(left[:, 1])), max(float(hi[1] - lo[1]), 0.02)
            self.tracers = TracerLine([x0, yc - h, zc], [x0, yc + h, zc], self.tracer_points,
                                      release_interval=period / 16.0, start_time=loop.t,
                                      max_age=period)
            self.tracers.sample(aero)
            return
        self.tracers.advance(aero, loop.t - self.tracers.time)

    def finish(self, sim: Any, out: Path) -> list[str]:
        """Write the animation, the flow plane and the tracers; their paths.

        Parameters
        ----------
        sim : papilio.simulate.Simulation
            The finished simulation.
        out : pathlib.Path
            Output folder.

        Returns
        -------
        list of str
            Paths of the files written.
        """
        if not self.active or not self.frames:
            return []
        start = time.perf_counter()
        try:
            return self._write(sim, out)
        finally:
            self.summary["demo_extras_s"] += time.perf_counter() - start

    def _write(self, sim: Any, out: Path) -> list[str]:
        from papilio.analysis.flowfield import UniformGrid, compute_flow_field
        from papilio.io.vtk import write_points
        from papilio.viz.animation import write_animation
        from papilio.viz.figures import plot_tracers, plot_velocity_plane

        files = [str(write_animation(list(self.frames), out / "flap.mp4", fps=10.0))]
        left = np.asarray(sim.aero.placed_panel_nodes()[0]).reshape(-1, 3)
        lo, hi = left.min(axis=0), left.max(axis=0)
        zc = float(np.mean(left[:, 2]))
        chord = max(float(hi[0] - lo[0]), 0.02)
        grid = UniformGrid.from_bounds([lo[0] - 0.5 * chord, lo[1] - chord, zc],
                                       [hi[0] + 2.0 * chord, hi[1] + chord, zc],
                                       (*self.plane_shape, 1))
        field = compute_flow_field(sim.aero, grid)
        files.append(str(field.write_vti(out / "flow_plane.vti")))
        files.append(str(plot_velocity_plane(field, out / "figures" / "flow_plane.png")))
        if self.tracers is not None and self.tracers.n_tracers:
            files.append(str(plot_tracers(self.tracers, out / "figures" / "tracers.png",
                                          snapshot=self.frames[-1])))
            files.append(str(write_points(out / "tracers.vtp", self.tracers.positions,
                                          {"age": self.tracers.age}, encoding="binary")))
        return files


def controlled_case_path() -> Path:
    """Where the shipped controlled case is (it may be absent in an installation).

    Returns
    -------
    pathlib.Path
        ``cases/yokoyama2013_controlled.toml`` of the checkout.
    """
    return Path(__file__).resolve().parents[3] / "cases" / f"{DEMO_CONTROLLED_CASE}.toml"


def controlled_demo_case(path: Path, flaps: int = DEMO_CONTROLLED_FLAPS):  # noqa: ANN201
    """The controlled demo's case: the shipped controlled case, perturbed, ``flaps`` flaps.

    Parameters
    ----------
    path
        The controlled case file.
    flaps
        Free flaps to fly.

    Returns
    -------
    papilio.simulate.config.Case
        The demo's case.
    """
    from papilio.io.case import load_case
    from papilio.simulate.config import PerturbationConfig

    case = load_case(path)
    # the orbit drifts downstream with the air (about 0.1 m a flap at 1.6 m/s): the travel
    # limit is widened so that only a tumble (360 deg of pitch) stops a flight
    ff = replace(case.free_flight, max_displacement=max(case.free_flight.max_displacement, 5.0))
    return replace(case, name="demo_" + case.name, free_flight=ff,
                   perturbation=PerturbationConfig(theta_t=DEMO_THETA_PERTURBATION)
                   ).with_flaps(flaps)


class ControlComparison:
    """The open-loop flight from the controlled flight's start, and Senda et al. 2012 Fig. 13.

    :meth:`install` flies the open loop first (the same case without ``[control]``), quietly;
    :meth:`finish` writes ``open_loop/results.nc`` and ``with_without_control.png`` and puts
    ``theta_t`` at the sampling instants of both flights, relative to the orbit's, into the
    summary (``closed_loop_*`` and ``open_loop_*`` keys).
    """

    def __init__(self) -> None:
        self.open_ds: Any = None
        self.open_stop = ""
        self.summary: dict[str, Any] = {}

    def install(self, sim: Any) -> None:
        """Fly the open loop (before the controlled run).

        Parameters
        ----------
        sim
            The controlled simulation (not run yet).
        """
        from papilio.errors import DivergenceError
        from papilio.simulate import Simulation
        from papilio.simulate.config import ControlConfig

        start = time.perf_counter()
        print(f"papilio demo: the open loop first ({sim.case.time.flaps} flaps, no control)",
              file=sys.stderr)
        open_sim = Simulation(replace(sim.case, control=ControlConfig()))
        try:
            self.open_ds = open_sim.run().dataset
        except DivergenceError as err:
            self.open_ds = err.dataset  # type: ignore[attr-defined]
            self.open_stop = str(err)
        self.summary["open_loop_wall_s"] = time.perf_counter() - start

    def finish(self, sim: Any, out: Path) -> list[str]:
        """Write the open loop's results and the comparison figure; their paths.

        Parameters
        ----------
        sim
            The controlled simulation after its run.
        out
            The demo folder.

        Returns
        -------
        list of str
            The files written.
        """
        from papilio.outputs import generalized
        from papilio.simulate import write_dataset
        from papilio.viz.control import plot_with_and_without_control

        ctl = sim.controller
        files: list[str] = []
        if self.open_ds is None or ctl is None:
            return files
        (out / "open_loop").mkdir(parents=True, exist_ok=True)
        path = out / "open_loop" / "results.nc"
        write_dataset(self.open_ds, str(path))
        files.append(str(path))
        closed = sim.result().dataset
        names = ctl.gains.state_names
        # the orbit's pitch at each sampling phase (period start; with two samples per period
        # also mid-period), and each sample's phase
        phases = ctl.gains.samples_per_period
        refs = [float(ctl.gains.reference(j)[1][names.index("theta_t")]) for j in range(phases)]
        times = [t for t, _, _ in ctl.log]
        files.append(str(plot_with_and_without_control(
            closed, self.open_ds, out / "with_without_control.png", theta_ref=refs,
            sample_times=times, title="Parantica sita B: with and without the sampled-data "
                                      "LQR (Senda et al. 2012 Fig. 13)")))
        s = ctl.summary()
        self.summary["closed_loop_max_abs_theta_t_deviation_rad"] = s.get(
            "max_abs_theta_t_deviation_rad")
        # after the first five flaps (issue 15's "back within 0.02 rad after 5 flaps")
        late = s.get("theta_t_deviation_rad", [])[5 * phases:]
        self.summary["closed_loop_max_abs_theta_t_deviation_after_5_flaps_rad"] = (
            float(np.max(np.abs(late))) if late else None)
        t = np.asarray(self.open_ds["time"].values, dtype=float)
        th = np.asarray(generalized(self.open_ds, "q").values, dtype=float)[:, 4]
        period = sim.case.period
        dev = [float(th[int(np.argmin(np.abs(t - tk)))] - refs[k % phases])
               for k, tk in enumerate(times) if tk <= t[-1] + 1e-9 * period]
        self.summary["open_loop_theta_t_deviation_rad"] = dev
        self.summary["open_loop_max_abs_theta_t_deviation_rad"] = (
            float(np.max(np.abs(dev))) if dev else None)
        self.summary["open_loop_flown_s"] = float(t[-1] - t[0]) if t.size else 0.0
        self.summary["open_loop_stopped"] = self.open_stop or "no"
        return files


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio demo``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code.
    """
    from papilio.commands.run import execute
    from papilio.files import output_folder

    output_folder(args.out)  # before the case: an empty or unwritable --out is one line
    controlled = controlled_case_path()
    if controlled.is_file():
        flaps = args.flaps if args.flaps is not None else DEMO_CONTROLLED_FLAPS
        case = controlled_demo_case(controlled, flaps)
        extras: list[Any] = [ControlComparison(), DemoExtras()]
    else:
        case = demo_case(args.flaps if args.flaps is not None else DEMO_FLAPS)
        extras = [DemoExtras()]
    return execute(case, Path(args.out), args.json, args.quiet, summary_file="summary.json",
                   divergence_ok=True, extras=extras, overwrite=args.overwrite)
