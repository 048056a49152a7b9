"""``python -m ekfteach``: the worked example and every figure, from the command line.

Commands: ``example`` prints the worked example, ``figures`` writes every figure,
``notebooks`` re-executes every notebook in place. ``python -m ekfteach COMMAND --help``.

Every option is checked before anything is drawn or written: a bad one exits 2 with one line on
stderr naming the flag. Only standard-library modules load at import, so ``--help`` and argument
errors answer at once; each command imports what it needs (numpy, filterpy, matplotlib) inside.
"""
import argparse
import glob
import math
import os
import subprocess
import sys
import time

from ekfteach.tools.files import replace_all

#: The names of :data:`ekfteach.presentation.figures.FIGURES`, here so that ``--help`` need not import matplotlib
#: (a test keeps the two equal).
FIGURE_NAMES = ("prediction_cloud", "measurement", "incremental_update", "batch_vs_incremental", "straight_line",
                "consistency", "heading_banana", "one_landmark", "filters_one_step", "filters_nees", "association",
                "update_cost")
#: Bounds that keep every scenario finite and the work bounded (a larger value is a typo, not a lecture).
MAX_STEPS = 1000
MAX_MAGNITUDE = 1e6
#: A map of more landmarks is not an exercise: the batch update inverts a 2N x 2N matrix (3000 took 97 s
#: and printed 1.3 GB of JSON).
MAX_LANDMARKS = 100


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        # one line, status 2: what an instructor's script can log
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def _number(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(v) or abs(v) > MAX_MAGNITUDE:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number of magnitude at most {MAX_MAGNITUDE:g}")
    return v


def _nonneg(text):
    v = _number(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 0 (a variance or a distance)")
    return v


def _positive(text):
    v = _nonneg(text)
    if v == 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return v


def _bounded_int(text, low, high, what):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not low <= v <= high:
        raise argparse.ArgumentTypeError(f"{text!r} must be from {low} to {high} ({what})")
    return v


def _digits(text):
    return _bounded_int(text, 1, 17, "a float holds 17 significant digits")


def _decimals(text):
    return _bounded_int(text, 0, 17, "a float holds 17 significant digits")


def _steps(text):
    return _bounded_int(text, 1, MAX_STEPS, "bounded work: a longer run is no longer one figure")


def _seed(text):
    return _bounded_int(text, 0, 2 ** 128, "numpy seeds are whole numbers >= 0")


def _confidence(text):
    v = _positive(text)
    if v >= 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be strictly between 0 and 1 (0.95 is 95 %)")
    return v


def _point(text):
    try:
        x, y = (_number(t) for t in text.split(","))
    except (ValueError, argparse.ArgumentTypeError):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a landmark X,Y of finite numbers of magnitude at most {MAX_MAGNITUDE:g}") from None
    return (x, y)


def _add_noise_options(p, what):
    p.add_argument("--control-var", nargs=2, type=_nonneg, metavar=("VAR_T", "VAR_PHI"),
                   help=f"diagonal of the lecture's R, the control covariance ({what})")
    p.add_argument("--measurement-var", nargs=2, type=_nonneg, metavar=("VAR_R", "VAR_PSI"),
                   help=f"diagonal of the lecture's Q, the measurement covariance per landmark ({what})")
    p.add_argument("--landmarks", nargs="+", type=_point, metavar="X,Y", help=f"landmark positions ({what})")


def _check_landmarks(args):
    if args.landmarks is not None and len(args.landmarks) > MAX_LANDMARKS:
        args.parser.error(f"--landmarks: {len(args.landmarks)} given, at most {MAX_LANDMARKS} (bounded work)")


def _given(argv, flags):
    """The user's own words for ``flags``, as typed (for a message that names them)."""
    words, keep = [], False
    for w in argv:
        if w.startswith("--"):
            keep = w.split("=")[0] in flags
        if keep:
            words.append(w)
    return " ".join(words) or " ".join(flags)


_NOISE_FLAGS = ("--seed", "--control-var", "--measurement-var", "--landmarks")
_SCENARIO_FLAGS = ("--steps", "--step-length", "--turn", "--sensing-range", "--control-var", "--measurement-var",
                   "--landmarks", "--seed")


def _example(args):
    _check_landmarks(args)
    if args.seed is None and (args.landmarks or args.control_var):
        flag = "--landmarks" if args.landmarks else "--control-var"
        args.parser.error(f"{flag} needs --seed: the handout's readings fit only its own case")
    import numpy as np

    from ekfteach.lecture.example import worked_example
    from ekfteach.presentation.report import render

    try:
        ex = worked_example(
            seed=args.seed,
            landmarks=args.landmarks,
            control_cov=None if args.control_var is None else np.diag(args.control_var),
            measurement_cov=None if args.measurement_var is None else np.diag(args.measurement_var),
        )
    except ValueError as exc:
        args.parser.error(f"{_given(args.argv, _NOISE_FLAGS)}: {exc}")
    if args.answer_template:
        from ekfteach.tools.grading import template_json

        sys.stdout.write(template_json(args.seed, len(ex["landmarks"])))
        return 0
    sys.stdout.write(render(ex, args.format, args.digits, args.decimals))
    return 0


def _scenario(args):
    import numpy as np

    from ekfteach.studies import simulation
    return {
        "n_steps": args.steps,
        "step_length": args.step_length,
        "turn": args.turn,
        "sensing_range": args.sensing_range,
        "landmarks": np.array(args.landmarks) if args.landmarks else simulation.LANDMARKS,
        "control_cov": np.diag(args.control_var) if args.control_var else simulation.CONTROL_COV,
        "measurement_cov": np.diag(args.measurement_var) if args.measurement_var else simulation.MEASUREMENT_COV,
    }


def _check_scenario(args, scenario):
    """Run the straight-line scenario once, whatever ``--only`` asks for: a bad option is refused before any drawing.

    Any warning (an overflow, an ill-conditioned solve) counts as a failure, so a refused run
    prints one line and nothing else.
    """
    import warnings

    from ekfteach.studies.simulation import straight_line_run
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            straight_line_run(args.seed, **scenario)
    except (ValueError, ArithmeticError, Warning) as exc:
        args.parser.error(f"{_given(args.argv, _SCENARIO_FLAGS)}: this straight-line run fails: {exc}")


def _progress(message):
    # progress only for a person at a terminal: a script's log gets the result or one error line
    if sys.stderr.isatty():
        print(message, file=sys.stderr, flush=True)


def _created_dirs(out):
    """The folders ``os.makedirs(out)`` would create, deepest last."""
    missing, path = [], os.path.abspath(out)
    while not os.path.exists(path):
        missing.append(path)
        path = os.path.dirname(path)
    return missing[::-1]


def _write_all(files, args):
    """Write every ``(path, data)`` into ``--out`` with :func:`ekfteach.tools.files.replace_all`.

    No existing file is touched until every file is written in full. On any failure (a full disk,
    ``ulimit -f``, Ctrl-C) only this run's temporary files are removed, and any folder this run
    created that is left empty; existing files, and other runs' files, stay as they were.
    Returns the number of files replaced.
    """
    created = _created_dirs(args.out)
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        args.parser.error(f"--out {args.out}: cannot create it ({exc.strerror})")
    if not os.access(args.out, os.W_OK | os.X_OK):
        _remove_empty(created)
        args.parser.error(f"--out {args.out}: directory is not writable")
    for path, _ in files:
        if os.path.isdir(path):
            _remove_empty(created)
            args.parser.error(f"--out {args.out}: {os.path.basename(path)} is a folder there; nothing was written")
    progress = {}
    try:
        replace_all(files, progress)
    except BaseException as exc:
        _remove_empty(created)
        failed, replaced = progress["path"], progress["replaced"]
        kept = "every existing file is unchanged" if replaced == 0 else f"{replaced} files were already replaced"
        what = "interrupted" if isinstance(exc, KeyboardInterrupt) else f"failed ({getattr(exc, 'strerror', None) or exc})"
        print(f"{args.parser.prog}: error: writing {failed} {what}; {replaced} of {len(files)} files written, {kept}",
              file=sys.stderr)
        raise SystemExit(130 if isinstance(exc, KeyboardInterrupt) else 1) from None
    return progress["replaced"]


def _remove_empty(dirs):
    for d in reversed(dirs):
        try:
            os.rmdir(d)
        except OSError:
            break


def _figures(args):
    _check_landmarks(args)
    scenario = _scenario(args)
    _check_scenario(args, scenario)
    from ekfteach.presentation.figures import FIGURES, figure_bytes

    names = list(dict.fromkeys(args.only)) if args.only else list(FIGURES)
    args.format = list(dict.fromkeys(args.format))  # --format png png: one file, counted once
    start = time.perf_counter()
    files = []
    # draw everything before touching the disk
    for k, name in enumerate(names, 1):
        _progress(f"[{k}/{len(names)}] drawing {name}")
        try:
            fig = FIGURES[name](args.seed, args.confidence, **scenario)
        except ValueError as exc:  # the checks above should have caught it; still one line, naming flags
            args.parser.error(f"{_given(args.argv, _SCENARIO_FLAGS)}: figure {name} fails: {exc}")
        files += [(os.path.join(args.out, f"{name}.{fmt}"), figure_bytes(fig, fmt)) for fmt in args.format]
    args.written = _write_all(files, args)
    for path, data in files:
        print(f"wrote {path} ({len(data)} bytes)")
    print(f"{len(files)} files ({len(names)} figures x {len(args.format)} formats) in {args.out}, seed {args.seed}, "
          f"{time.perf_counter() - start:.1f} s")
    return 0


#: What a stored widget output says where no kernel runs it (a static viewer, the course site).
WIDGET_TEXT = "(interactive sliders: run this notebook in JupyterLab to use them; the figure below shows the defaults)"


def _tidy(path):
    """Make a re-run notebook diff only where its content changed.

    Joins adjacent stream outputs (how prints split into messages depends on timing) and drops
    widget views (their model ids are random on every run, and without a live kernel they show
    nothing). The widget's text repr (``VBox(children=(HBox(...``) is what a static viewer would
    show instead; it is replaced by :data:`WIDGET_TEXT`.
    """
    import nbformat

    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        outputs = []
        for out in cell.outputs:
            if out.output_type == "display_data" and "application/vnd.jupyter.widget-view+json" in out.data:
                del out.data["application/vnd.jupyter.widget-view+json"]
                out.data["text/plain"] = WIDGET_TEXT
            prev = outputs[-1] if outputs else None
            if out.output_type == "stream" and prev is not None and prev.output_type == "stream" and prev.name == out.name:
                prev.text += out.text
            else:
                outputs.append(out)
        cell.outputs = outputs
    nb.metadata.pop("widgets", None)
    nbformat.write(nb, path)


def _notebooks(args):
    paths = sorted(glob.glob(os.path.join(args.dir, "[0-9]*.py")))
    if not paths:
        args.parser.error(f"--dir {args.dir}: no numbered notebook sources (NN_name.py)")
    if args.only is not None:
        if not all(n.strip() for n in args.only):  # "" starts every name: an empty shell variable would run them all
            args.parser.error("--only: an empty name matches every notebook; give NN or NN_name")
        unknown = [n for n in args.only if not any(os.path.basename(p).startswith(n) for p in paths)]
        if unknown:
            args.parser.error(f"--only {' '.join(unknown)}: no notebook in {args.dir} starts with that")
        paths = [p for p in paths if any(os.path.basename(p).startswith(n) for n in args.only)]
    for k, py in enumerate(paths, 1):
        nb = py[:-3] + ".ipynb"
        print(f"[{k}/{len(paths)}] {nb}", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        # the jupytext .py file is the source; the .ipynb keeps the outputs nbval checks
        subprocess.run([sys.executable, "-m", "jupytext", "--quiet", "--to", "ipynb", "--update", py, "-o", nb], check=True)
        subprocess.run([sys.executable, "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute", "--inplace",
                        "--ExecutePreprocessor.record_timing=False", "--ExecutePreprocessor.timeout=600",
                        "--ExecutePreprocessor.kernel_name=python3",
                        "--log-level=WARN", nb], check=True)
        _tidy(nb)
        print(f"executed {nb} in {time.perf_counter() - t0:.1f} s")
    return 0


def _grade(args):
    _check_landmarks(args)
    import numpy as np

    from ekfteach.tools import grading

    try:
        overrides = {"landmarks": args.landmarks,
                     "control_cov": None if args.control_var is None else np.diag(args.control_var),
                     "measurement_cov": None if args.measurement_var is None else np.diag(args.measurement_var)}
        return grading.run_cli(args.answers, args.seed, args.format, args.digits, args.csv, args.plot, overrides)
    except grading.AnswersError as exc:
        args.parser.error(str(exc))


def _student_edition(args):
    from ekfteach.tools import edition

    try:
        written = edition.write_edition(args.dir, args.out)
    except ValueError as exc:
        args.parser.error(str(exc))
    for path in written:
        print(f"wrote {path}")
    return 0


def _site(args):
    from ekfteach.tools.site import build

    try:
        names = build(args.out)
    except ValueError as exc:
        args.parser.error(str(exc))
    except RuntimeError as exc:
        print(f"{args.parser.prog}: {exc}; nothing written to {args.out}", file=sys.stderr)
        return 1
    print(f"wrote the site ({len(names)} notebooks) to {args.out}; preview: python -m http.server -d {args.out}")
    return 0


def build_parser():
    parser = _Parser(prog="python -m ekfteach", description=__doc__.split("\n\n")[0].split(": ", 1)[1])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ex = sub.add_parser("example", help="print the handout's worked example, or a new one with --seed",
                        description="Print every quantity of the worked example (handout section 2): "
                                    "without --seed the reference case of docs/errata.md, with --seed a new exercise "
                                    "of the same shape with control and reading noise drawn from R and Q.")
    ex.add_argument("--seed", type=_seed, default=None, help="draw new noise (default: the reference case)")
    ex.add_argument("--format", choices=["text", "markdown", "latex", "json"], default="text")
    ex.add_argument("--digits", type=_digits, default=4,
                    help="significant digits per number in text, markdown, latex (1-17, default 4)")
    ex.add_argument("--decimals", type=_decimals, default=None,
                    help="fixed decimals instead of significant digits (0-17)")
    _add_noise_options(ex, "needs --seed; default: the handout's")
    ex.add_argument("--answer-template", action="store_true",
                    help="print a blank answers file (JSON, every entry null) for this seed, for `grade`")
    ex.set_defaults(run=_example, parser=ex)

    gr = sub.add_parser("grade", help="grade a student's hand-worked example; a folder of them: the class summary",
                        description="Grade the numbers in ANSWERS (a JSON file like `example --answer-template`) "
                                    "against the worked example, entry by entry to --digits significant digits, and "
                                    "name the known mistakes whose computation reproduces the wrong ones. ANSWERS "
                                    "a folder: every *.json in it, one per student, and a summary.")
    gr.add_argument("answers", metavar="ANSWERS", help="an answers file, or a folder of them (class mode)")
    gr.add_argument("--seed", type=_seed, default=None,
                    help="the exercise `example --seed N` drew (default: each file's own seed, else the reference case)")
    gr.add_argument("--format", choices=["text", "json"], default="text")
    gr.add_argument("--digits", type=_digits, default=4, help="significant digits that must be right (default 4)")
    gr.add_argument("--csv", metavar="FILE", help="class mode: write the summary table as CSV")
    gr.add_argument("--plot", metavar="FILE", help="class mode: write a bar chart of the summary (.png, .pdf, .svg)")
    _add_noise_options(gr, "the same as given to `example`")
    gr.set_defaults(run=_grade, parser=gr)

    se = sub.add_parser("student-edition", help="write the notebooks with solutions replaced by stubs",
                        description="Write the notebooks of --dir into --out with every cell tagged `solution` "
                                    "replaced by a stub to fill in and every <details> answer removed.")
    se.add_argument("--out", required=True, help="output directory (created if missing)")
    se.add_argument("--dir", default="notebooks", help="the instructor's notebooks (default notebooks/)")
    se.set_defaults(run=_student_edition, parser=se)

    fg = sub.add_parser("figures", help="write every figure the notebooks show",
                        description="Write every figure the notebooks show, by name, byte-identical for the "
                                    "same options and seed. Existing files are replaced only when every figure "
                                    "has been drawn and written in full; a failed or interrupted run leaves "
                                    "them as they were.")
    fg.add_argument("--out", default="figures", help="output directory (default figures/)")
    fg.add_argument("--format", nargs="+", choices=["png", "pdf", "svg"], default=["png", "pdf", "svg"])
    fg.add_argument("--seed", type=_seed, default=0, help="seed of the sampled poses and the simulated run (default 0)")
    fg.add_argument("--only", nargs="+", choices=FIGURE_NAMES, help="only these figures")
    fg.add_argument("--steps", type=_steps, default=20,
                    help=f"straight-line run: number of steps (1 to {MAX_STEPS}, default 20)")
    fg.add_argument("--step-length", type=_positive, default=1.0, help="straight-line run: T per step (default 1)")
    fg.add_argument("--turn", type=_number, default=0.0, help="straight-line run: phi per step in rad (default 0)")
    fg.add_argument("--sensing-range", type=_nonneg, default=3.0, help="straight-line run: sensing range (default 3)")
    fg.add_argument("--confidence", type=_confidence, default=0.95,
                    help="ellipse confidence level, chi-square with 2 degrees of freedom (default 0.95)")
    _add_noise_options(fg, "straight-line run; default: R = diag(0.0025, 0.0016), Q = diag(0.01, 0.0025)")
    fg.set_defaults(run=_figures, parser=fg)

    nb = sub.add_parser("notebooks", help="re-execute every notebook in place (for maintainers)",
                        description="Rebuild each notebooks/NN_*.ipynb from its jupytext source NN_*.py and "
                                    "execute it top to bottom in place, without timing metadata.")
    nb.add_argument("--dir", default="notebooks", help="notebook directory (default notebooks/)")
    nb.add_argument("--only", nargs="+", metavar="NN", help="only the notebooks whose names start with these (03 06_errata)")
    nb.set_defaults(run=_notebooks, parser=nb)

    st = sub.add_parser("site", help="build the course as a static website that works offline",
                        description="Build the course as a static HTML website (Sphinx, myst-nb): the notebooks "
                                    "with their stored outputs (not re-executed), the errata, every figure and "
                                    "the API reference, with MathJax and everything else served locally. The "
                                    "site is built in a temporary directory and swapped into DIR only when "
                                    "the build succeeds (warnings are errors).")
    st.add_argument("--out", required=True, metavar="DIR",
                    help="output directory: new, empty, or a previous site build (which is replaced); any "
                         "other non-empty directory is refused")
    st.set_defaults(run=_site, parser=st)
    return parser


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(argv)
    args.argv = argv
    try:
        return args.run(args)
    except KeyboardInterrupt:
        done = getattr(args, "written", 0)
        print(f"{args.parser.prog}: interrupted; " + (f"all {done} files were already written" if done else
                                                      "nothing was written"), file=sys.stderr)
        return 130
