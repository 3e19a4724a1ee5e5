// Loading SPD folders into model training / evaluation samples, through the project's one
// decode + resize path (seal::scenarios::decode_rgb_file), so seal-train, seal-eval and the
// vehicle agent see the same pixels. Helper of the model tools (not a component library).
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "seal/model/trainer.hpp"
#include "seal/scenarios/sample.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::model::tools {

// Token grid of a model's image encoder (rows x cols of visual tokens per view); 0 x 0 = none.
struct SemanticGrid {
  int rows = 0;
  int cols = 0;
};
// The grid of `config` (view size / encoder stride). Throws ConfigError if it does not tile.
SemanticGrid token_grid(const ModelConfig& config);

// Group (0..kSemanticGroups-1, trainer.hpp) of a seal::scenarios::SemanticClass id; -1 for
// unknown ids (255 and unused values), which count toward no group.
int semantic_group(std::uint8_t class_id);

// Pre-training targets of one view (TrainSample::vehicle_semantic layout) from a semantic map
// of any size: the map is cut into grid.rows x grid.cols cells (cell r spans rows
// [r*h/rows, (r+1)*h/rows)), and each group's value is min(1, fraction of the cell's pixels /
// 0.02). Throws std::invalid_argument when the map is smaller than the grid or ids.size() != w*h.
std::vector<float> semantic_token_targets(const std::vector<std::uint8_t>& ids, int width,
                                          int height, SemanticGrid grid);

// Hazard-cell target of the infrastructure view (TrainSample::infra_hazard_cells) from boxes
// given as fractions of the image (seal::scenarios::Sample::infra_hazard_boxes): the image is
// cut into grid.rows x grid.cols equal cells, and a cell's value is min(1, the summed area of
// the boxes' overlaps with the cell / cell area / 0.02) (overlapping boxes count twice). No
// boxes: all 0. Throws std::invalid_argument for an empty grid or a box outside [0,1] / inverted.
std::vector<float> hazard_cell_targets(const std::vector<seal::scenarios::Sample::ImageBox>& boxes,
                                       SemanticGrid grid);

// How many messages of dropped frames LoadedSet keeps (and load_spd prints).
inline constexpr std::size_t kDroppedExamples = 5;

struct LoadedSet {
  std::vector<TrainSample> samples;           // images at the model input size
  std::vector<seal::scenarios::Sample> meta;  // same order: obstacles, labels, paths
  // Frames dropped because an image, semantic map or hazard box failed, and by reason: an
  // image's seal::scenarios::failure_name ("missing", "empty_file", "truncated",
  // "dimensions_over_cap", "size_mismatch", ...), "semantic_map" or "hazard_boxes".
  std::size_t decode_errors = 0;
  std::map<std::string, std::size_t> dropped_by_reason;
  std::vector<std::string> dropped_examples;  // the first kDroppedExamples messages, frame order
};

// Reads every sample of the SPD `roots` (all sequences, normal / snow / fog), decodes both
// views to view_width x view_height with `threads` workers. `max_samples` > 0 keeps every
// k-th sample so that at most that many remain (deterministic). Throws SpdError (bad folder).
// A frame whose image fails to read or decode (see image_io.hpp: non-regular files, the file and
// dimension caps, and a header size other than the calibration's are refused) is dropped and
// counted by reason; a warning with the counts and the first kDroppedExamples messages goes to
// stderr (also without `progress`).
// With a non-empty `semantic` grid, each view's seal/semantic map becomes its pre-training
// target (semantic_token_targets); a view without a map gets none. The same grid places the
// infrastructure view's hazard-cell target (hazard_cell_targets of Sample::infra_hazard_boxes)
// on frames whose sidecar names the class-2 road users (Sample::infra_hazard_known).
// `reader` applies to every root (e.g. its sequences from an official split, read_split); the
// frames the reader drops (timestamps going backwards) and the pairs it does not use
// (contradicted by their timestamps) are named on stderr.
LoadedSet load_spd(const std::vector<std::string>& roots, int view_height, int view_width,
                   int threads, std::size_t max_samples = 0, bool progress = true,
                   SemanticGrid semantic = {}, const seal::scenarios::ReaderOptions& reader = {});

// Each sample's world: seal::scenarios::source_world of its sequence over the roots'
// seal/sequences.json (weather copies and hazard twins go with their original; a sequence id
// listed in two roots takes the first root's entry; a sequence no sidecar lists is its own
// world). Frames of one world are correlated, so held-out splits group by it. Throws SpdError.
std::vector<std::string> sample_worlds(const std::vector<std::string>& roots, const LoadedSet& set);

// Cross-fitting: the fold (0..folds-1) of each sample's world (sample_worlds); the
// worlds of `set`, in sorted order, are dealt round-robin into the folds. Throws ConfigError for
// folds < 2 and SpdError (bad folder).
std::vector<int> world_folds(const std::vector<std::string>& roots, const LoadedSet& set,
                             int folds);

// Keeps the samples (and their meta) whose fold is `fold` (`keep` true) or is not (`keep` false).
void select_fold(LoadedSet& set, const std::vector<int>& folds_of, int fold, bool keep);

// Waypoints of a scenarios sample in the model's type.
Trajectory to_trajectory(const seal::scenarios::Sample& s);

}  // namespace seal::model::tools
