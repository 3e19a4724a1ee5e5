// A bird's-eye replay of closed-loop episodes as one self-contained HTML page (inline script and
// data, a canvas; no external resources): per episode the map, and per arm the ego's box over
// time beside the expert's ego as a ghost, the other road users coloured by which camera saw
// them at the latest planning tick, each tick's plan, the RSU pole and the collision point;
// controls for episode, arm, play/pause and time; each arm's metrics in a header. The episodes
// must have been run with EpisodeOptions::record_scene (and record_ticks). docs/closed-loop.md.
#pragma once

#include <string>
#include <vector>

#include "seal/closedloop/episode.hpp"
#include "seal/closedloop/evaluation.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::closedloop {

// One arm of an episode; the pointers must outlive replay_html (metrics may be null).
struct ReplayArm {
  std::string arm;
  const EpisodeResult* result = nullptr;
  const EpisodeMetrics* metrics = nullptr;
};

struct ReplayEpisode {
  int episode = 0;
  const seal::scenarios::WorldMap* map = nullptr;
  std::vector<ReplayArm> arms;
  const EpisodeResult* expert = nullptr;  // drawn as the ghost ego (null: no ghost)
};

// The page. Once its script has parsed the data and drawn the first frame, the element
// #replay-status reads "ok <N> episodes" (on a script error: "error: <message>").
[[nodiscard]] std::string replay_html(const std::string& title,
                                      const std::vector<ReplayEpisode>& episodes);

}  // namespace seal::closedloop
