// Checkpoint files: a render's state (integrators/integrator.h, Checkpointing) behind a header
// that says what it was written for (the settings that change the image, and a hash of the scene
// file) and a hash of the state's bytes. Written to a temporary file and renamed, so a crash or a
// kill during the write leaves the previous checkpoint as it was; read back only when the header
// matches the render asking for it and the state's hash holds.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace neumann {

/// What a checkpoint belongs to, as (name, value) pairs in a fixed order.
using CheckpointIdentity = std::vector<std::pair<std::string, std::string>>;

/// 64-bit FNV-1a of the bytes, as 16 hex digits.
std::string content_hash(const std::string& bytes);

bool write_checkpoint(const std::string& path, const CheckpointIdentity& id, const std::string& state, int spp_done,
                      std::string& error);

/// The state of the checkpoint at path if it was written for `id`; otherwise false and error says
/// why: the file is missing or damaged, or which settings differ (theirs and ours).
bool read_checkpoint(const std::string& path, const CheckpointIdentity& id, std::string& state, int& spp_done,
                     std::string& error);

}  // namespace neumann
