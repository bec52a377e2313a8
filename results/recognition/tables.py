#!/usr/bin/env python3
"""Prints the tables of README.md from the summary.csv files of results/recognition/ (stdlib)."""
import csv, glob, os
here = os.path.dirname(os.path.abspath(__file__))
rows = {}
for f in sorted(glob.glob(os.path.join(here, "*", "summary.csv"))):
    run = os.path.basename(os.path.dirname(f))
    for r in csv.DictReader(open(f)):
        rows[(run, r["feature_set"])] = r
def cell(run, fs):
    r = rows.get((run, fs))
    if not r: return "-"
    return "%.1f (%.1f-%.1f)" % tuple(100 * float(r[k]) for k in ("mean", "ci_low", "ci_high"))
F = "lbp+si+tsd+bsp"
print("Table 5.1 style (5-fold x 10, ideal sensor):")
for name, run, fs in [("FINDDD+BoF+SVM(linear)", "ideal_finddd_svm-linear_5x10", "finddd"),
                      ("FINDDD+BoF+SVM(rbf)", "ideal_finddd_svm-rbf_5x10", "finddd"),
                      ("L-S-T-B+RF", "ideal_rf_5x2", F), ("L-S-T-B+GP(linear)", "ideal_gp-linear_5x10", F),
                      ("L-S-T-B+GP(rbf)", "ideal_gp_5x10", F), ("L-S-T-B+SVM(linear)", "ideal_svm-linear_5x10", F),
                      ("L-S-T-B+SVM(rbf)", "ideal_svm-rbf_5x10", F)]:
    print("| %s | %s |" % (name, cell(run, fs)))
print("\nTable 5.2 style (SVM rbf, 5-fold x 10): ideal | xtion")
for name, fs, a, b in [("FINDDD+BoF", "finddd", "ideal_finddd_svm-rbf_5x10", "xtion_finddd_svm-rbf_5x10")] + \
        [(n, fs, "ideal_svm-rbf_5x10", "xtion_svm-rbf_5x10") for n, fs in
         [("BSP+LLC", "bsp"), ("LBP", "lbp"), ("SI", "si"), ("TSD", "tsd"), ("L-S-T", "lbp+si+tsd"), ("L-S-T-B", F)]]:
    print("| %s | %s | %s |" % (name, cell(a, fs), cell(b, fs)))
print("\nTable 6.2 style (2-fold x 10, ideal): svm-linear | svm-rbf | gp-linear | gp-rbf")
for name, fs, pre in [("L-S-T-B", F, "ideal_"), ("FINDDD+BoF", "finddd", "ideal_finddd_")]:
    print("| %s | %s |" % (name, " | ".join(cell(pre + c + "_2x10", fs) for c in ["svm-linear", "svm-rbf", "gp-linear", "gp"])))
print("| L-S-T-B, xtion | - | - | - | %s |" % cell("xtion_gp_2x10", F))
print("\nPer-class accuracy (fused L-S-T-B):")
for run in ["ideal_svm-rbf_5x10", "xtion_svm-rbf_5x10", "ideal_gp_2x10", "xtion_gp_2x10"]:
    r = rows.get((run, F))
    if r:
        print("| %s | %s |" % (run, " | ".join("%.1f" % (100 * float(r[k])) for k in r if k.startswith("acc_"))))
