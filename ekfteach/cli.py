"""``python -m ekfteach``: the worked example and every figure, from the command line.

Commands: ``example`` prints the worked example, ``figures`` writes every figure,
``notebooks`` re-executes every notebook in place. ``python -m ekfteach COMMAND --help``.
"""
import argparse
import glob
import os
import subprocess
import sys
import time

import numpy as np

from . import simulation
from .example import worked_example
from .report import render


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        # one line, status 2: what an instructor's script can log
        self.exit(2, f"{self.prog}: error: {message}\n")


def _nonneg(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not np.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number >= 0 (a variance or a distance)")
    return v


def _positive(text):
    v = _nonneg(text)
    if v == 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return v


def _count(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be at least 1")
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


def _confidence(text):
    v = _positive(text)
    if v >= 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be strictly between 0 and 1 (0.95 is 95 %)")
    return v


def _point(text):
    try:
        x, y = (float(t) for t in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a landmark X,Y") from None
    if not (np.isfinite(x) and np.isfinite(y)):
        raise argparse.ArgumentTypeError(f"{text!r} must be finite")
    return (x, y)


def _add_noise_options(p, what):
    p.add_argument("--control-var", nargs=2, type=_nonneg, metavar=("VAR_T", "VAR_PHI"),
                   help=f"diagonal of the lecture's R, the control covariance ({what})")
    p.add_argument("--measurement-var", nargs=2, type=_nonneg, metavar=("VAR_R", "VAR_PSI"),
                   help=f"diagonal of the lecture's Q, the measurement covariance per landmark ({what})")
    p.add_argument("--landmarks", nargs="+", type=_point, metavar="X,Y", help=f"landmark positions ({what})")


def _example(args):
    try:
        ex = worked_example(
            seed=args.seed,
            landmarks=args.landmarks,
            control_cov=None if args.control_var is None else np.diag(args.control_var),
            measurement_cov=None if args.measurement_var is None else np.diag(args.measurement_var),
        )
    except ValueError as exc:
        args.parser.error(str(exc))
    if args.answer_template:
        from .grading import template_json

        sys.stdout.write(template_json(args.seed, len(ex["landmarks"])))
        return 0
    sys.stdout.write(render(ex, args.format, args.digits, args.decimals))
    return 0


def _scenario(args):
    return {
        "n_steps": args.steps,
        "step_length": args.step_length,
        "turn": args.turn,
        "sensing_range": args.sensing_range,
        "landmarks": np.array(args.landmarks) if args.landmarks else simulation.LANDMARKS,
        "control_cov": np.diag(args.control_var) if args.control_var else simulation.CONTROL_COV,
        "measurement_cov": np.diag(args.measurement_var) if args.measurement_var else simulation.MEASUREMENT_COV,
    }


def _figures(args):
    from .figures import FIGURES, figure_bytes

    names = args.only or list(FIGURES)
    start = time.perf_counter()
    rendered = []
    scenario = _scenario(args)
    # draw everything before touching the disk, so a bad option leaves nothing behind
    for k, name in enumerate(names, 1):
        print(f"[{k}/{len(names)}] drawing {name}", file=sys.stderr, flush=True)
        try:
            fig = FIGURES[name](args.seed, args.confidence, **scenario)
        except ValueError as exc:
            args.parser.error(f"{name}: {exc}")
        rendered += [(os.path.join(args.out, f"{name}.{fmt}"), figure_bytes(fig, fmt)) for fmt in args.format]
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        args.parser.error(f"--out {args.out}: cannot create it ({exc.strerror})")
    if not os.access(args.out, os.W_OK):
        args.parser.error(f"--out {args.out}: directory is not writable")
    written = []
    try:
        for path, data in rendered:
            with open(path, "wb") as fh:
                written.append(path)
                fh.write(data)
    except OSError as exc:
        for path in written:
            os.remove(path)
        args.parser.error(f"writing {path}: {exc.strerror}; removed the {len(written) - 1} files already written")
    for path, data in rendered:
        print(f"wrote {path} ({len(data)} bytes)")
    print(f"{len(rendered)} files ({len(names)} figures x {len(args.format)} formats) in {args.out}, seed {args.seed}, "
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
    if args.only:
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
    from . import grading

    try:
        overrides = {"landmarks": args.landmarks,
                     "control_cov": None if args.control_var is None else np.diag(args.control_var),
                     "measurement_cov": None if args.measurement_var is None else np.diag(args.measurement_var)}
        return grading.run_cli(args.answers, args.seed, args.format, args.digits, args.csv, args.plot, overrides)
    except grading.AnswersError as exc:
        args.parser.error(str(exc))


def _student_edition(args):
    from . import edition

    try:
        written = edition.write_edition(args.dir, args.out)
    except ValueError as exc:
        args.parser.error(str(exc))
    for path in written:
        print(f"wrote {path}")
    return 0


def build_parser():
    parser = _Parser(prog="python -m ekfteach", description=__doc__.split("\n\n")[0].split(": ", 1)[1])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ex = sub.add_parser("example", help="print the handout's worked example, or a new one with --seed",
                        description="Print every quantity of the worked example (handout section 2): "
                                    "without --seed the reference case of ERRATA.md, with --seed a new exercise "
                                    "of the same shape with control and reading noise drawn from R and Q.")
    ex.add_argument("--seed", type=int, default=None, help="draw new noise (default: the reference case)")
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
    gr.add_argument("--seed", type=int, default=None,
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
                                    "same options and seed.")
    fg.add_argument("--out", default="figures", help="output directory (default figures/)")
    fg.add_argument("--format", nargs="+", choices=["png", "pdf", "svg"], default=["png", "pdf", "svg"])
    fg.add_argument("--seed", type=int, default=0, help="seed of the sampled poses and the simulated run (default 0)")
    from .figures import FIGURES
    fg.add_argument("--only", nargs="+", choices=list(FIGURES), help="only these figures")
    fg.add_argument("--steps", type=_count, default=20, help="straight-line run: number of steps (default 20)")
    fg.add_argument("--step-length", type=_positive, default=1.0, help="straight-line run: T per step (default 1)")
    fg.add_argument("--turn", type=float, default=0.0, help="straight-line run: phi per step in rad (default 0)")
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
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    return args.run(args)
