"""experiments/peers/success_table.py: SB3 CSVs and cfgail run directories side by side, the
rows every run reached (or their multiples of --every), mean ± sample std (n) per column, the
first steps at each --bar.

usage: success_table_test.py PYTHON SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def main():
    python, source = sys.argv[1], sys.argv[2]
    script = os.path.join(source, "experiments", "peers", "success_table.py")
    with tempfile.TemporaryDirectory() as tmp:
        # two SB3 seeds to 6,000 steps, two cfgail runs to 4,000: rows 2,000 and 4,000 only
        write(f"{tmp}/sb3-s0.csv", "env_steps,wall_s,wall_per_1000_steps,test_success\n"
              "2000,1,0.5,0.2\n4000,2,0.5,1.0\n6000,3,0.5,1.0\n")
        write(f"{tmp}/sb3-s1.csv", "env_steps,wall_s,wall_per_1000_steps,test_success\n"
              "2000,1,0.5,0.4\n4000,2,0.5,0.8\n6000,3,0.5,1.0\n")
        for seed, (a, b) in enumerate([(0.9, 1.0), (1.0, 1.0)]):
            write(f"{tmp}/her-s{seed}/progress.csv",
                  f"epoch,env_steps,test/success_rate\n1,2000,{a}\n2,4000,{b}\n")
        out = subprocess.run([python, script, f"SB3={tmp}/sb3-s*.csv", f"her={tmp}/her-s*"],
                             capture_output=True, text=True)
        lines = out.stdout.splitlines()
        expected = ["| env steps | SB3 | her |",
                    "|---|---|---|",
                    "| 2,000 | 0.30 ± 0.14 (n 2) | 0.95 ± 0.07 (n 2) |",
                    "| 4,000 | 0.90 ± 0.14 (n 2) | 1.00 ± 0.00 (n 2) |",
                    "| first mean >= 0.9 | 4,000 | 2,000 |"]
        problems = [] if out.returncode == 0 else [f"exit {out.returncode}: {out.stderr}"]
        problems += [f"expected {e!r}, got {g!r}" for e, g in zip(expected, lines + [""] * 5)
                     if e != g]
        # --every keeps the rows at its multiples; each --bar its own row, over every shared step
        out = subprocess.run([python, script, f"SB3={tmp}/sb3-s*.csv", f"her={tmp}/her-s*",
                              "--every", "4000", "--bar", "0.3", "--bar", "0.9"],
                             capture_output=True, text=True)
        expected = ["| env steps | SB3 | her |",
                    "|---|---|---|",
                    "| 4,000 | 0.90 ± 0.14 (n 2) | 1.00 ± 0.00 (n 2) |",
                    "| first mean >= 0.3 | 2,000 | 2,000 |",
                    "| first mean >= 0.9 | 4,000 | 2,000 |"]
        lines = out.stdout.splitlines()
        problems += [f"--every, --bar: expected {e!r}, got {g!r}"
                     for e, g in zip(expected, lines + [""] * 5) if e != g]
        # a glob that matches nothing is one clear line and a non-zero exit
        bad = subprocess.run([python, script, f"SB3={tmp}/none-*.csv"], capture_output=True,
                             text=True)
        if bad.returncode == 0 or "matches no run" not in bad.stderr:
            problems.append(f"an empty glob: exit {bad.returncode}, {bad.stderr!r}")
    for p in problems:
        print(p)
    print(f"success_table_test: {len(problems)} problems")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
