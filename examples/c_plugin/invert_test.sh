#!/usr/bin/env bash
# Behaviour test of org.example.c.invert through `saccade node`, with numpy as the oracle:
# default params give 255 - x; low/high give low + high - clip(x, low, high); low > high is
# refused at create with a message naming both params.
# Usage: invert_test.sh SACCADE_EXE PLUGIN_DIR WORK_DIR
set -euo pipefail
saccade=$1 plugin_dir=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
export SACCADE_PLUGIN_PATH=$plugin_dir
py=/usr/bin/python3

# Odd width, so a row-stride mistake cannot hide behind alignment.
"$py" - "$work/in.png" <<'PY'
import sys, cv2, numpy as np
rng = np.random.default_rng(7)
cv2.imwrite(sys.argv[1], rng.integers(0, 256, size=(23, 37), dtype=np.uint8))
PY

"$saccade" node org.example.c.invert --input "image=$work/in.png" --output "inverted=$work/neg.png"
"$saccade" node org.example.c.invert --param low=50 --param high=200 \
  --input "image=$work/in.png" --output "inverted=$work/range.png"

"$py" - "$work" <<'PY'
import sys, cv2, numpy as np
w = sys.argv[1]
x = cv2.imread(w + "/in.png", cv2.IMREAD_UNCHANGED).astype(np.int32)
neg = cv2.imread(w + "/neg.png", cv2.IMREAD_UNCHANGED)
rng = cv2.imread(w + "/range.png", cv2.IMREAD_UNCHANGED)
assert neg is not None and neg.shape == x.shape and neg.dtype == np.uint8, "neg.png: bad shape/type"
assert (neg.astype(np.int32) == 255 - x).all(), "default params: expected 255 - x"
assert (rng.astype(np.int32) == 250 - np.clip(x, 50, 200)).all(), "low=50 high=200: wrong output"
print("invert: outputs match numpy")
PY

# Cross-param rule: low > high must be refused with a message, not produce an image.
if "$saccade" node org.example.c.invert --param low=200 --param high=50 \
     --input "image=$work/in.png" --output "inverted=$work/bad.png" 2>"$work/bad.err"; then
  echo "invert: low=200 high=50 was accepted" >&2; exit 1
fi
grep -q "low" "$work/bad.err" && grep -q "high" "$work/bad.err" ||
  { echo "invert: the refusal does not name the params:" >&2; cat "$work/bad.err" >&2; exit 1; }
[ ! -e "$work/bad.png" ] || { echo "invert: an output was written despite the error" >&2; exit 1; }
echo "invert: low > high refused: $(cat "$work/bad.err")"
