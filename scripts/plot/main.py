"""Entry point of granlc's figures: `/usr/bin/python3 main.py JOB.json`.

The granlc commands (cli/PlotCommand.cpp, cli/CompareExperimentCommand.cpp,
cli/ReportCommand.cpp) write the job file: task ("plot", "experiment" or "report"), the
input runs with the theory computed in C++, the output path and the figure size. This
script writes the outputs atomically and a result JSON (job["result"]) that the command
copies into its summary. Exit status 2 with "error: <message>" on stderr for bad input.
"""
import json
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from errors import InputError  # noqa: E402


def run(job):
    task = job["task"]
    if task == "plot":
        import kinds
        from runs import open_runs
        runs = open_runs(job["runs"], job["kind"])
        try:
            p = kinds.make(job["kind"], runs, job["width"], job["height"], job["dpi"], job)
            return p.save(job["out"], job["dpi"])
        finally:
            for r in runs:
                r.close()
    if task == "experiment":
        import experiment
        return experiment.plot(job)
    if task == "report":
        import report
        return report.build(job)
    raise RuntimeError(f"unknown task {task!r}")


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        job = json.load(f)
    try:
        result = run(job)
    except InputError as e:
        sys.stderr.write(f"error: {e}\n")
        return 2
    except Exception:  # noqa: BLE001 - reported as an internal error by the command
        traceback.print_exc()
        return 4
    with open(job["result"], "w", encoding="utf-8") as f:
        json.dump(result, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
