#!/usr/bin/env bash
# The recognition experiment of results/recognition/README.md. Usage:
#   bash results/recognition/run.sh WORK_DIR [ITEMS CONFIGS]
# (defaults 6 items x 8 configurations; the thesis size is 10 x 21 = 1050 samples:
#  bash results/recognition/run.sh /data/sim 10 21).
# Datasets and feature files go to WORK_DIR, the summaries to results/recognition/.
set -euo pipefail
W=${1:?work dir}; ITEMS=${2:-6}; CONFIGS=${3:-8}
CB=${CB:-build/apps/clothbench}
R=results/recognition
mkdir -p "$W"
# 1. The dataset, ideal and Xtion (the same states).
$CB dataset make --out "$W/ideal" --xtion-out "$W/xtion" --items "$ITEMS" --configs "$CONFIGS" --seed 1
# 2. The three real CTU depth maps (millimetres, no mask) in the layout; categories from their
#    YAML: pants -> 04 jeans, polo -> 01 t-shirt.
D=../shared/data/ctu-spread-garments
$CB dataset import --depth $D/cloD00023.png --out "$W/ctu" --category 4 --item 23
$CB dataset import --depth $D/cloD01158.png --out "$W/ctu" --category 1 --item 1158
$CB dataset import --depth $D/cloD02321.png --out "$W/ctu" --category 4 --item 2321
# 3. Features (VGA surface options); each sensor its own BSP codebook; CTU with the ideal one
#    and the Xtion one.
for s in ideal xtion; do
  $CB recognition features --dataset "$W/$s" --kinect --train-codebook "$W/cb_$s.txt" --out "$W/f_$s.csv"
  $CB recognition features --dataset "$W/ctu" --kinect --codebook "$W/cb_$s.txt" --out "$W/f_ctu_$s.csv"
  $CB recognition features --dataset "$W/$s" --kinect --features finddd --train-codebook "$W/cbf_$s.txt" --out "$W/ff_$s.csv"
done
# 4. Cross-validation by item.
$CB recognition cv --features "$W/f_ideal.csv" --classifier svm-rbf --folds 5 --repeats 10 --predict "$W/f_ctu_ideal.csv" --out $R/ideal_svm-rbf_5x10
$CB recognition cv --features "$W/f_xtion.csv" --classifier svm-rbf --folds 5 --repeats 10 --predict "$W/f_ctu_xtion.csv" --out $R/xtion_svm-rbf_5x10
for c in svm-linear gp gp-linear; do
  $CB recognition cv --features "$W/f_ideal.csv" --classifier $c --folds 5 --repeats 10 --no-block-study --out $R/ideal_${c}_5x10
done
# The random forest (2000 trees) is the slow one: README's run used RF_REPEATS=2.
RFR=${RF_REPEATS:-10}
$CB recognition cv --features "$W/f_ideal.csv" --classifier rf --folds 5 --repeats $RFR --no-block-study --out $R/ideal_rf_5x$RFR
for s in ideal xtion; do
  for c in svm-linear svm-rbf; do
    $CB recognition cv --features "$W/ff_$s.csv" --classifier $c --folds 5 --repeats 10 --out $R/${s}_finddd_${c}_5x10
  done
done
for c in svm-linear svm-rbf gp gp-linear; do
  $CB recognition cv --features "$W/f_ideal.csv" --classifier $c --folds 2 --repeats 10 --no-block-study --out $R/ideal_${c}_2x10
  $CB recognition cv --features "$W/ff_ideal.csv" --classifier $c --folds 2 --repeats 10 --out $R/ideal_finddd_${c}_2x10
done
$CB recognition cv --features "$W/f_ideal.csv" --classifier gp --folds 2 --repeats 10 --no-block-study --predict "$W/f_ctu_ideal.csv" --out $R/ideal_gp_2x10
$CB recognition cv --features "$W/f_xtion.csv" --classifier gp --folds 2 --repeats 10 --no-block-study --predict "$W/f_ctu_xtion.csv" --out $R/xtion_gp_2x10
