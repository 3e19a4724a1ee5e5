# Session 15's runs (model card "Session 15"), two jobs at a time, from the project root:
#   make -f models/session15.mk -j2 -k        (B=DIR: where the seal-* binaries are; default build/bin)
# Needs data/s10-train, data/s12-val, data/s9-test and the session 11 / 14 runs the configs start
# from (runs/s11-warm-stage1*, runs/s14-ctxcells*; models/README.md has their commands).
B ?= build/bin
SEEDS := 1 2 3
sfx = $(if $(filter 1,$(1)),,-seed$(1))
EVAL_TEST = $(B)/seal-eval --data data/s9-test --threads 1 --quiet
out/s15:
	mkdir -p $@
define xfit_rules
runs/s15-xfit-cells-f0$(call sfx,$(1))/cells.pt:
	$(B)/seal-train --config models/train-s15-xfit-cells-f0$(call sfx,$(1)).yaml --quiet > out/s15/train-xfit-cells-f0$(call sfx,$(1)).log 2>&1
runs/s15-xfit-cells-f1$(call sfx,$(1))/cells.pt:
	$(B)/seal-train --config models/train-s15-xfit-cells-f1$(call sfx,$(1)).yaml --quiet > out/s15/train-xfit-cells-f1$(call sfx,$(1)).log 2>&1
out/s15/xfit-maps-f0$(call sfx,$(1)).csv: runs/s15-xfit-cells-f0$(call sfx,$(1))/cells.pt
	$(B)/seal-eval --checkpoint $$< --data data/s10-train --world-folds 2 --fold 0 --threads 1 --quiet --hazard-maps-out $$@ > $$@.log 2>&1
out/s15/xfit-maps-f1$(call sfx,$(1)).csv: runs/s15-xfit-cells-f1$(call sfx,$(1))/cells.pt
	$(B)/seal-eval --checkpoint $$< --data data/s10-train --world-folds 2 --fold 1 --threads 1 --quiet --hazard-maps-out $$@ > $$@.log 2>&1
out/s15/xfit-maps$(call sfx,$(1)).csv: out/s15/xfit-maps-f0$(call sfx,$(1)).csv out/s15/xfit-maps-f1$(call sfx,$(1)).csv
	(cat $$(word 1,$$^); tail -n +2 $$(word 2,$$^)) > $$@.tmp && mv $$@.tmp $$@
runs/s15-xfit$(call sfx,$(1))/teacher.pt: out/s15/xfit-maps$(call sfx,$(1)).csv
	$(B)/seal-train --config models/train-s15-xfit$(call sfx,$(1)).yaml --quiet > out/s15/train-xfit$(call sfx,$(1)).log 2>&1
runs/s15-mapdrop$(call sfx,$(1))/teacher.pt:
	$(B)/seal-train --config models/train-s15-mapdrop$(call sfx,$(1)).yaml --quiet > out/s15/train-mapdrop$(call sfx,$(1)).log 2>&1
out/s15/eval-xfit$(call sfx,$(1)).json: runs/s15-xfit$(call sfx,$(1))/teacher.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s15/eval-xfit$(call sfx,$(1)).csv --hazard-maps-out out/s15/maps-xfit$(call sfx,$(1)).csv > $$@.log 2>&1
out/s15/eval-mapdrop$(call sfx,$(1)).json: runs/s15-mapdrop$(call sfx,$(1))/teacher.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s15/eval-mapdrop$(call sfx,$(1)).csv --hazard-maps-out out/s15/maps-mapdrop$(call sfx,$(1)).csv > $$@.log 2>&1
endef
$(foreach s,$(SEEDS),$(eval $(call xfit_rules,$(s))))

define fc_rules
runs/s15-fcells$(call sfx,$(1))/cells.pt:
	$(B)/seal-train --config models/train-s15-fcells$(call sfx,$(1)).yaml --quiet > out/s15/train-fcells$(call sfx,$(1)).log 2>&1
runs/s15-fcoracle$(call sfx,$(1))/teacher.pt: runs/s15-fcells$(call sfx,$(1))/cells.pt
	$(B)/seal-train --config models/train-s15-fcoracle$(call sfx,$(1)).yaml --quiet > out/s15/train-fcoracle$(call sfx,$(1)).log 2>&1
runs/s15-fcvonly$(call sfx,$(1))/teacher_noinfra.pt: runs/s15-fcells$(call sfx,$(1))/cells.pt
	$(B)/seal-train --config models/train-s15-fcvonly$(call sfx,$(1)).yaml --quiet > out/s15/train-fcvonly$(call sfx,$(1)).log 2>&1
out/s15/eval-fcoracle$(call sfx,$(1)).json: runs/s15-fcoracle$(call sfx,$(1))/teacher.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s15/eval-fcoracle$(call sfx,$(1)).csv --hazard-maps-out out/s15/maps-fcoracle$(call sfx,$(1)).csv > $$@.log 2>&1
out/s15/eval-fcvonly$(call sfx,$(1)).json: runs/s15-fcvonly$(call sfx,$(1))/teacher_noinfra.pt
	$(EVAL_TEST) --checkpoint $$< --json $$@ --csv out/s15/eval-fcvonly$(call sfx,$(1)).csv > $$@.log 2>&1
endef
$(foreach s,$(SEEDS),$(eval $(call fc_rules,$(s))))
# all-zero maps: a header and one row of 28 zeros per data/s9-test frame (as out/s14/zero-maps.csv)
out/s15/zero-maps.csv: out/s15/eval-xfit.json
	awk -F, 'NR == 1 { printf "sequence,frame"; for (i = 0; i < 28; ++i) printf ",m%d", i; print "" } \
	         NR > 1 { printf "%s,%s", $$1, $$2; for (i = 0; i < 28; ++i) printf ",0"; print "" }' out/s15/eval-xfit.csv > $@
out/s15/eval-%-zeromap.json: out/s15/zero-maps.csv
	$(EVAL_TEST) --checkpoint runs/s15-$*/teacher.pt --hazard-maps out/s15/zero-maps.csv --json $@ --csv out/s15/eval-$*-zeromap.csv > $@.log 2>&1

all: | out/s15
all: $(foreach s,$(SEEDS),out/s15/eval-xfit$(call sfx,$(s)).json out/s15/eval-mapdrop$(call sfx,$(s)).json out/s15/eval-mapdrop$(call sfx,$(s))-zeromap.json)
all: $(foreach s,$(SEEDS),out/s15/eval-fcoracle$(call sfx,$(s)).json out/s15/eval-fcvonly$(call sfx,$(s)).json)
.DEFAULT_GOAL := all
