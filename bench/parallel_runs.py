"""Runs a pvbatch script under mpirun for the parallel benchmarks and
collects what each process printed as a RESULT {json} line."""
import json
import os
import re
import shutil
import subprocess


def _mpirun(launcher, processes, script, *args):
    # A pvpython parent is an MPI singleton: its Open MPI variables would
    # make the nested mpirun think it runs inside a job.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    return subprocess.run([shutil.which("mpirun"), "--allow-run-as-root", "--oversubscribe", "-np", str(processes),
                           launcher, "--sym", script] + [str(a) for a in args], capture_output=True, text=True, env=env)


def run_script(launcher, processes, script, *args):
    """Runs the script on the processes; raises SystemExit with the output when it fails."""
    done = _mpirun(launcher, processes, script, *args)
    if done.returncode != 0:
        raise SystemExit("the %d-process run failed:\n%s%s" % (processes, done.stdout[-3000:], done.stderr[-3000:]))
    return done


def run(launcher, processes, script, *args):
    """The RESULT dictionaries of the processes; raises SystemExit with the
    output when the run fails."""
    done = _mpirun(launcher, processes, script, *args)
    # The processes share stdout: their lines may run into each other.
    results = [json.loads(m) for m in re.findall(r"RESULT (\{[^}]*\})", done.stdout)]
    if done.returncode != 0 or len(results) != processes:
        raise SystemExit("the %d-process run failed:\n%s%s" % (processes, done.stdout[-3000:], done.stderr[-3000:]))
    return sorted(results, key=lambda r: r["rank"])
