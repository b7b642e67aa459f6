// A later flight registered to the model through the flights already registered, without clicks
// (issue 17). Each flight's map points are described where its keyframes observe them (SIFT
// descriptors at the observed pixels, upright, one size), and keyframes of the new flight are
// matched (Lowe's ratio test) against keyframes of the registered flights, each new keyframe
// against the registered keyframes it matches best: every match pairs a point of the new map
// with a registered point, whose CAD position the earlier registration gives. The similarity
// cad_from_map is estimated from these 3D-3D pairs robustly (RANSAC over 3-point Horn, then Horn
// on the inliers) and refined against the model as the first flight's is
// (registration/refine.hpp: point-to-surface, with the inlier pairs as anchors instead of clicks).
// Refused, with the counts, when too few pairs agree: the flights do not overlap, or it is another
// building.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/registration/refine.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct FlightRegistrationOptions {
  int keyframes = 16;            // of the new flight, spread evenly over it
  int reference_keyframes = 48;  // of the registered flights (none excluded), spread evenly
  int candidates = 3;  // registered keyframes matched per new keyframe, most matches first
  double descriptor_size_fraction = 0.025;  // SIFT keypoint size, of the image width
  double ratio = 0.8;                       // Lowe's ratio test
  int ransac_iterations = 2000;
  std::uint64_t seed = 1;
  double inlier_m = 0.10;  // a pair agrees when the similarity puts it this close (CAD, metres)
  int min_inliers = 40;    // pairs that agree, for a registration
  double min_inlier_share = 0.2;  // ... and this share of all pairs (docs/flights.md)
  int min_keyframes = 3;          // new keyframes with min_keyframe_inliers agreeing pairs each
  int min_keyframe_inliers = 8;
  int max_anchors = 3000;    // inlier pairs given to the refinement (evenly chosen beyond this)
  bool refine = true;        // the refinement against the model after the similarity
  RefineOptions refinement;  // its options (no scale search: the pairs fix the scale)
  int threads = 0;           // images decoded and matched at once; 0 = all cores
  std::function<void(const std::string& stage, int done, int total)> progress;

  FlightRegistrationOptions();
  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

// One keyframe of the new flight as matched.
struct FlightKeyframeMatch {
  std::int64_t keyframe_id = 0;
  std::string image;
  int matches = 0;  // ratio-test pairs with registered points, over its candidate keyframes
  int inliers = 0;  // of those, agreeing with the similarity
  std::vector<std::int64_t> matched_with;  // the registered keyframes (their ids; flights below)
  std::vector<std::int64_t> matched_flights;
};

struct FlightRegistrationReport {
  bool success = false;
  std::string message;  // why not, with the counts
  Sim3d cad_from_map;   // the new map's frame into the CAD frame
  std::vector<FlightKeyframeMatch> keyframes;
  int reference_keyframes = 0;   // registered keyframes matched against
  int matches = 0, inliers = 0;  // pairs, summed over the new keyframes
  double inlier_share = 0;       // inliers / matches
  int keyframes_agreeing = 0;    // new keyframes with min_keyframe_inliers inliers
  double inlier_rms_m = 0;       // of the inlier pairs against the similarity (before refining)
  bool refined = false;
  RefineReport refinement;
};

// Registers `flight` (its map, its images in `images_dir`) through every registered flight of
// `project` (their images resolved against `project_file`). Reads images; changes nothing.
FlightRegistrationReport RegisterFlightThroughFlights(const ProjectData& project,
                                                      const std::filesystem::path& project_file,
                                                      const ProjectFlight& flight,
                                                      const std::filesystem::path& images_dir,
                                                      const RayCaster& scene,
                                                      const FlightRegistrationOptions& options);

// The registered flight's keyframes checked against the model together with keyframes of the
// registered flights (metric/keyframe_check.hpp, the registered ones trusted): where both see the
// same wall, do they show the same thing? A repetitive building can fool the matching — one
// facade's windows and bricks matched onto another's — and such a flight sits on the model as
// well as the right one; what it shows where the registered flights see that wall does not agree.
struct FlightCheckOptions {
  int reference_keyframes = 48;      // of the registered flights, spread evenly
  double max_excluded_share = 0.25;  // of the new keyframes: more excluded, the registration fails
  KeyframeCheckOptions check;
  Status Check() const;
};
struct FlightCheckReport {
  bool agrees = false;              // excluded share within max_excluded_share
  std::string message;              // when not, why
  int keyframes = 0, excluded = 0;  // of the new flight
  int pairs_with_registered = 0, agreeing = 0, disagreeing = 0;  // view pairs across flights
  KeyframeCheckReport check;  // of the combined keyframes: the registered ones first
};
FlightCheckReport CheckFlightAgainstFlights(const ProjectData& project,
                                            const std::filesystem::path& project_file,
                                            const ProjectFlight& flight,
                                            const std::filesystem::path& images_dir,
                                            const CadModel& cad,
                                            const FlightCheckOptions& options = {});

}  // namespace plumbline
