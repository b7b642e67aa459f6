// Parts of a map and maps put together (issue 12, split reconstructions). An SfM run over a flight
// with weak overlap between facades comes out as several models, each in its own frame and scale
// (COLMAP: 52 images as models of 34 and 18). plumbline keeps them in one SlamMap: the keyframes
// connected through shared map points are one part, and a part has a meaningful pose relative
// to another only when something (the clicks, re-localisation, clicks of its own) places it.
#pragma once

#include <vector>

#include "plumbline/slam/slam_map.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// Per keyframe (map order), its part: keyframes that observe a common map point are in one
// part, transitively. Parts are numbered 0.. by their first keyframe in map order; a keyframe
// that observes no point is a part of its own. Observations of keyframes the map lacks are ignored.
std::vector<int> KeyframeParts(const SlamMap& map);
int PartCount(const std::vector<int>& parts);

// The keyframes with keep[k] (map order) and the points that only they observe (a point also seen
// by a keyframe left out links the parts; it is left out too). Cameras: all of them.
SlamMap SubMap(const SlamMap& map, const std::vector<bool>& keep);

// Maps of one set of images (the models of one COLMAP database: image and camera ids shared)
// put into one: keyframes of all, points renumbered (each model numbers its own from 1), cameras
// once (a camera id with other intrinsics in a later map, as COLMAP refines them per model, is
// given a new id). Refuses a keyframe id or image in two maps.
Result<SlamMap> MergeMaps(const std::vector<SlamMap>& maps);

}  // namespace plumbline
