# Session 16's runs (model card "Session 16"): seeds 4-6 of the session-15 frozen-context recipe
# (fcoracle), its like-for-like control (fcvonly) and the best vehicle-only recipe (vonly-plain),
# each seed from its own shared stage 1. Two jobs at a time, from the project root:
#   make -f models/session16.mk -j2 -k        (B=DIR: where the seal-* binaries are; default build/bin)
# Needs data/s10-train, data/s12-val, data/s9-test, data/s16-test and the session 11 / 15 runs of
# seeds 1-3 (models/README.md has their commands).
B ?= build/bin
SEEDS := 4 5 6
EVAL_TEST = $(B)/seal-eval --data data/s9-test --threads 1 --quiet
out/s16:
	mkdir -p $@
define seed_rules
runs/s11-warm-stage1-seed$(1)/teacher_noinfra_epoch004.pt: | out/s16
	$(B)/seal-train --config models/train-s11-warm-stage1-seed$(1).yaml --quiet > out/s16/train-stage1-seed$(1).log 2>&1
runs/s11-warm-vonly-plain-seed$(1)/teacher_noinfra.pt: runs/s11-warm-stage1-seed$(1)/teacher_noinfra_epoch004.pt
	$(B)/seal-train --config models/train-s11-warm-vonly-plain-seed$(1).yaml --quiet > out/s16/train-vonly-plain-seed$(1).log 2>&1
runs/s15-fcells-seed$(1)/cells.pt: runs/s11-warm-stage1-seed$(1)/teacher_noinfra_epoch004.pt
	$(B)/seal-train --config models/train-s15-fcells-seed$(1).yaml --quiet > out/s16/train-fcells-seed$(1).log 2>&1
runs/s15-fcoracle-seed$(1)/teacher.pt: runs/s15-fcells-seed$(1)/cells.pt
	$(B)/seal-train --config models/train-s15-fcoracle-seed$(1).yaml --quiet > out/s16/train-fcoracle-seed$(1).log 2>&1
runs/s15-fcvonly-seed$(1)/teacher_noinfra.pt: runs/s15-fcells-seed$(1)/cells.pt
	$(B)/seal-train --config models/train-s15-fcvonly-seed$(1).yaml --quiet > out/s16/train-fcvonly-seed$(1).log 2>&1
out/s16/eval-fcoracle-seed$(1).json: runs/s15-fcoracle-seed$(1)/teacher.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s16/eval-fcoracle-seed$(1).csv --hazard-maps-out out/s16/maps-fcoracle-seed$(1).csv > $$@.log 2>&1
out/s16/eval-fcvonly-seed$(1).json: runs/s15-fcvonly-seed$(1)/teacher_noinfra.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s16/eval-fcvonly-seed$(1).csv > $$@.log 2>&1
out/s16/eval-vonly-plain-seed$(1).json: runs/s11-warm-vonly-plain-seed$(1)/teacher_noinfra.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s16/eval-vonly-plain-seed$(1).csv > $$@.log 2>&1
endef
$(foreach s,$(SEEDS),$(eval $(call seed_rules,$(s))))

# The second held-out set, data/s16-test (seal-gen seed 916: 480 worlds' sequences of 5 frames,
# normal + snow + fog; models/README.md "Session 16"), for every seed 1-6 of the three arms.
EVAL_T16 = $(B)/seal-eval --data data/s16-test --threads 1 --quiet
ALL_SEEDS := 1 2 3 $(SEEDS)
sfx = $(if $(filter 1,$(1)),,-seed$(1))
define t16_rules
out/s16/t16-fcoracle-seed$(1).json: runs/s15-fcoracle$(call sfx,$(1))/teacher.pt | out/s16
	$(EVAL_T16) --checkpoint $$< --json $$@ --csv out/s16/t16-fcoracle-seed$(1).csv > $$@.log 2>&1
out/s16/t16-fcvonly-seed$(1).json: runs/s15-fcvonly$(call sfx,$(1))/teacher_noinfra.pt | out/s16
	$(EVAL_T16) --checkpoint $$< --json $$@ --csv out/s16/t16-fcvonly-seed$(1).csv > $$@.log 2>&1
out/s16/t16-vonly-plain-seed$(1).json: runs/s11-warm-vonly-plain$(call sfx,$(1))/teacher_noinfra.pt | out/s16
	$(EVAL_T16) --checkpoint $$< --json $$@ --csv out/s16/t16-vonly-plain-seed$(1).csv > $$@.log 2>&1
endef
$(foreach s,$(ALL_SEEDS),$(eval $(call t16_rules,$(s))))
t16 = $(foreach s,$(1),out/s16/t16-fcoracle-seed$(s).json out/s16/t16-fcvonly-seed$(s).json out/s16/t16-vonly-plain-seed$(s).json)

all: $(foreach s,$(SEEDS),out/s16/eval-fcoracle-seed$(s).json out/s16/eval-fcvonly-seed$(s).json out/s16/eval-vonly-plain-seed$(s).json)
all: $(call t16,$(ALL_SEEDS))
t16-early: $(call t16,1 2 3)
.PHONY: all t16-early
.DEFAULT_GOAL := all
