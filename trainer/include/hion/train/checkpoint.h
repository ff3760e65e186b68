// Hion trainer — checkpoints: the state between two training rounds, resumable bit for bit.
//
// JSON: {"format": "hion-checkpoint", "version": 1, "config": {...}, "parent": "...",
//        "state": {"stage", "round", "trust_region_radius", "iterations", "seconds"},
//        "params": [...]}  (docs/formats.md)
#ifndef HION_TRAIN_CHECKPOINT_H_
#define HION_TRAIN_CHECKPOINT_H_

#include <string>

#include "hion/model/spec.h"
#include "hion/train/trainer.h"

namespace hion::train {

inline constexpr const char* kCheckpointFormat = "hion-checkpoint";

struct Checkpoint {
  model::TrainingConfig config;
  std::string parent;
  TrainingState state;
};

/// Writes atomically: an interrupted write leaves the previous checkpoint intact.
bool SaveCheckpoint(const std::string& path, const Checkpoint& checkpoint, std::string* error);
/// Reads and validates (format, version, config, parameter count and finiteness).
bool LoadCheckpoint(const std::string& path, Checkpoint* checkpoint, std::string* error);

}  // namespace hion::train

#endif  // HION_TRAIN_CHECKPOINT_H_
