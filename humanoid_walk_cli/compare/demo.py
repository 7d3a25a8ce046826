"""``compare --demo`` (``make demo``): the comparison of the ``DEMO`` preset, timed against this machine's bare
PyBullet loop, then the clip of the DAgger student walking alone beside its teacher.

A wall time means little without the machine's speed, so the demo times the bare loop at its start and at its end
(``humanoid_walk_env.bare_loop.machine_speed``) and prints both, with the wall time scaled to a machine whose bare
loop runs ``SLOW_MACHINE`` control steps per second: the demo is sized to stay within ``GOAL_SECONDS`` there. On a
shared machine it also gives the CPU time scaled by the bare loop's CPU-clock speed, a figure the load leaves
alone.
"""

from __future__ import annotations

import math
import os
import pathlib
import time
from dataclasses import dataclass
from typing import Any

#: The bare-loop speed (control steps per second) of the slowest machine the demo is sized for, and its goal there.
SLOW_MACHINE = 650.0
GOAL_SECONDS = 300.0
#: The bare loop's measurement: the best of this many runs of this many control steps (about 2.5 s at 1,300 steps/s;
#: each of the three measurements costs the demo that much wall time, more on a busy machine).
SPEED_REPEATS = 3
SPEED_STEPS = 1000
#: The clip's file in the output folder.
GIF_NAME = "dagger_walk.gif"
#: The reset seed of the clip: the evaluation seed of seed 0's runs (``train``'s evaluation resets from seed + 10000).
GIF_SEED = 10_000


@dataclass(frozen=True)
class DemoTiming:
    """How long the demo took, and on how fast a machine.

    :param bare_loop: this machine's bare-loop speed, control steps per second, measured at the start and at the
        end (a shared machine's load moves in between)
    :param wall_seconds: the demo's wall time, both measurements of the bare loop included
    :param cpu_seconds: CPU time (user + sys) of the demo's process and its workers
    :param cores: the machine's cores
    :param load: the 1-minute load average at the start and at the end (nan where the platform has none)
    :param bare_loop_cpu: the bare loop's speed by this process's CPU clock (a core's own speed, the waits for a
        core on a busy machine left out), measured at the end; nan: not measured
    """

    bare_loop: tuple[float, float]
    wall_seconds: float
    cpu_seconds: float
    cores: int = 2
    load: tuple[float, float] = (math.nan, math.nan)
    bare_loop_cpu: float = math.nan

    @property
    def speed(self) -> float:
        """The machine's bare-loop speed during the demo: the mean of the two measurements."""
        return 0.5 * (self.bare_loop[0] + self.bare_loop[1])

    @property
    def scaled_seconds(self) -> float:
        """The wall time on a machine whose bare loop runs ``SLOW_MACHINE`` steps/s: this one's, in proportion."""
        return self.wall_seconds * self.speed / SLOW_MACHINE

    @property
    def work_seconds(self) -> float:
        """The CPU time shared out over the cores and scaled by the CPU-clock bare loop: what the wall time would be
        on a ``SLOW_MACHINE`` with every core free if the demo's work split evenly over them (a lower bound: it
        does not, quite), whatever the load here."""
        return self.cpu_seconds / self.cores * self.bare_loop_cpu / SLOW_MACHINE

    def describe(self) -> str:
        """The console's and ``results.md``'s line."""
        verdict = "met" if self.scaled_seconds <= GOAL_SECONDS else "missed"
        busy = self.cpu_seconds / (self.cores * self.wall_seconds)
        work = ""
        if math.isfinite(self.bare_loop_cpu):
            work = (
                f"; by the CPU clock the bare loop ran {self.bare_loop_cpu:.0f} steps/s, so the CPU time over "
                f"{self.cores} free cores scales to {self.cpu_seconds:.0f} s / {self.cores} x {self.bare_loop_cpu:.0f}"
                f" / {SLOW_MACHINE:.0f} = {self.work_seconds:.0f} s (a lower bound, whatever the load)"
            )
        return (
            f"wall time {self.wall_seconds:.0f} s, CPU {self.cpu_seconds:.0f} s (user + sys of all its processes: "
            f"{busy:.0%} of {self.cores} cores' time); this machine's bare PyBullet loop ran {self.bare_loop[0]:.0f} "
            f"control steps/s at the start and {self.bare_loop[1]:.0f} at the end (mean {self.speed:.0f}); scaled to "
            f"a bare loop of {SLOW_MACHINE:.0f} steps/s: {self.wall_seconds:.0f} s x {self.speed:.0f} / "
            f"{SLOW_MACHINE:.0f} = {self.scaled_seconds:.0f} s (goal <= {GOAL_SECONDS:.0f} s: {verdict}); load "
            f"average {self.load[0]:.1f} at the start, {self.load[1]:.1f} at the end{work}"
        )


def run_demo(config: Any, clip_seconds: float | None = None, speed_steps: int = SPEED_STEPS) -> int:
    """Time the bare loop, run the comparison, film the clip, time the bare loop again, and print (and add to
    ``results.md``) the timing. A comparison that was interrupted or had a run fail ends there.

    :param config: the comparison (``CompareConfig`` of the ``DEMO`` preset, or a smaller one in tests)
    :param clip_seconds: simulated seconds of the clip (None: ``side_by_side.SECONDS``)
    :param speed_steps: control steps of each of the bare loop's timed runs
    :return: the comparison's exit code
    """
    from humanoid_walk_cli.compare.run import compare
    from humanoid_walk_env.bare_loop import machine_speed

    start, cpu_start, load_start = time.perf_counter(), _cpu_seconds(), _load()
    first = _bare_loop(speed_steps, "at the start")
    code = compare(config)
    if code != 0:
        return code  # interrupted (Ctrl-C) or a run failed: no clip, and no more waiting for the timing
    rounds = student_rounds(config)
    for line in rounds:
        print(line, flush=True)
    film_demo(config, clip_seconds)
    last = _bare_loop(speed_steps, "at the end")
    core = machine_speed(speed_steps, 2, clock=time.process_time)
    wall, cpu = time.perf_counter() - start, _cpu_seconds() - cpu_start
    timing = DemoTiming((first, last), wall, cpu, os.cpu_count() or 1, (load_start, _load()), core)
    print(f"demo: {timing.describe()}", flush=True)
    results = pathlib.Path(config.out) / "results.md"
    if results.exists():
        text = results.read_text()
        if rounds:
            items = "\n".join(f"- {line.removeprefix('demo: ')}" for line in rounds)
            text += f"\n## The DAgger student's rounds\n\n{items}\n"
        results.write_text(text + f"\n## Time\n\n`compare --demo`: {timing.describe()}.\n")
    return code


def student_rounds(config: Any) -> list[str]:
    """One line per DAgger round of seed 0's student trained here (``DAgger.history``, saved in its zip): the
    teacher's share, the labels so far, and the student alone on its evaluation seeds; then the round it kept.
    Empty where no student was trained.

    :param config: the comparison
    """
    path = pathlib.Path(config.out) / "logs" / "dagger" / f"{config.envs[0]}_1" / f"{config.envs[0]}.zip"
    if "dagger" not in config.algos or not path.exists():
        return []
    from tree_agents.dagger import DAgger

    student = DAgger.load(str(path), device="cpu")
    lines, n = [], len(student.eval_seeds)
    for r in student.history:
        if "eval_mean_distance" not in r:
            continue  # no evaluation seeds: nothing measured alone
        end = f"{r['eval_falls']} of {n} fell, the shortest after {r['eval_min_length']} steps"
        lines.append(
            f"demo: DAgger round {r['round']}: teacher acts {r['beta']:.2f} of the time, {r['labels']} labels; the "
            f"student alone walks {r['eval_mean_distance']:.1f} m per episode ({end if r['eval_falls'] else 'no fall'})"
        )
    if lines:
        seeds = ", ".join(str(s) for s in student.eval_seeds)
        cut = f", at most {student.eval_max_steps} steps" if student.eval_max_steps else ""
        lines.append(f"demo: DAgger kept round {student.best_round} (the student alone from reset seeds {seeds}{cut})")
    return lines


def _bare_loop(steps: int, when: str) -> float:
    from humanoid_walk_env.bare_loop import machine_speed

    speed = machine_speed(steps, SPEED_REPEATS)
    print(
        f"demo: this machine's bare PyBullet loop runs {speed:.0f} control steps/s {when} (humanoid_walk_env."
        f"bare_loop: position control, v0's body, best of {SPEED_REPEATS} x {steps:,} steps)",
        flush=True,
    )
    return speed


def demo_panels(config: Any) -> list[Any]:
    """The clip's agents, left to right: the teacher (BalancedGait, seed 0's run here), the DAgger student trained
    here (seed 0), and the shipped DAgger student (``pretrained_runs``' run, else the latest) where one is shipped
    (the demo's own, on its small budget, may not walk yet).

    :param config: the comparison
    """
    from humanoid_walk_cli.compare.shipped import has_shipped
    from humanoid_walk_cli.compare.side_by_side import Panel

    logs = str(pathlib.Path(config.out) / "logs")
    budget = config.per_algo.get("dagger", {}).get("control_steps", config.control_steps)
    panels = [
        Panel("teacher: BalancedGait", logs, "balanced-gait", 1),
        Panel(f"DAgger student, trained here\n({budget / 1000:g}k labels), no controller", logs, "dagger", 1),
    ]
    run = config.pretrained_runs.get("dagger", 0)
    if has_shipped(config.pretrained_folder, "dagger", config.envs[0], run):
        shipped = f"DAgger student, shipped\n({f'run {run}' if run else 'the latest'}), no controller"
        panels.append(Panel(shipped, config.pretrained_folder, "dagger", run))
    return panels


def film_demo(config: Any, seconds: float | None = None) -> pathlib.Path:
    """Film ``demo_panels`` side by side on the first ground into ``<out>/GIF_NAME`` and print what each showed.

    :param config: the comparison
    :param seconds: simulated seconds of the clip (None: ``side_by_side.SECONDS``)
    :return: the GIF's path
    """
    from humanoid_walk_cli.compare.side_by_side import SECONDS, film

    path = pathlib.Path(config.out) / GIF_NAME
    env_id = config.envs[0]
    seconds = SECONDS if seconds is None else seconds
    shown = film(demo_panels(config), env_id, path, seed=GIF_SEED, seconds=seconds)
    print(
        f"demo: {path}: the first {seconds:g} s from reset seed {GIF_SEED} on {env_id}, greedy, no aid, side by side "
        f"(the table above has the full 1,000-step episodes):",
        flush=True,
    )
    for panel in shown:
        print("  " + panel.describe().replace("\n", " "), flush=True)
    return path


def _cpu_seconds() -> float:
    # The workers are this process's children: the pool has ended (and been waited for) when compare returns.
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _load() -> float:
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):  # not on every platform
        return math.nan
