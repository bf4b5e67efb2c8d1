#pragma once
/// \file
/// The canonical form of a sample as a recording and the viewer keep it: only the message.
/// The control-path types are fixed-size (idl/tauguard_msgs.idl: "counts say how many entries
/// are valid"); writers reuse their samples and leave stale values in the entries beyond the
/// counts and in character arrays after their terminating NUL. None of it is part of the
/// message. canonicalize() zeroes it in place: the valid entries are untouched, the CDR stays
/// the type's (same size, same layout: any omgidl reader decodes it), and the zeroed tails
/// compress to almost nothing.
///
/// Per type: JointState q, dq, tau_measured beyond n; TorqueCommand tau beyond n; ContactPairs
/// pairs beyond n, environment beyond n_environment, obstacles beyond n_obstacles, and the
/// character arrays (expired_source, each reported obstacle's source); ControllerStatus
/// activation, distance, link_a, link_b beyond n_pairs; LatencyReport stages beyond n_stages and
/// its character arrays; ObstacleSet obstacles beyond n and source. A count larger than its
/// array (an invalid sample) zeroes nothing. The other types are left as they are.

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstring>

#include "idl/tauguard_msgs.h"

namespace tauguard::record {

void canonicalize(msg::JointState& m);
void canonicalize(msg::TorqueCommand& m);
void canonicalize(msg::ContactPairs& m);
void canonicalize(msg::ControllerStatus& m);
void canonicalize(msg::LatencyReport& m);
void canonicalize(msg::ObstacleSet& m);
/// Types without counts (TaskTarget, the descriptions): nothing to zero.
template <typename T>
void canonicalize(T&) {}

/// \brief The canonical CDR of \p sample (encapsulation header included) into \p out:
/// canonicalize(), then serialized by \p type (the fastddsgen PubSubType) into a buffer zeroed
/// first, since the serializer skips the CDR alignment padding without writing it. \p out grows
/// only if it is smaller than the type's bound (reserve it once). Returns the serializer's result.
template <typename T, typename PubSub>
bool serializeCanonical(T& sample, PubSub& type,
                        eprosima::fastrtps::rtps::SerializedPayload_t& out) {
  const std::uint32_t need = type.getSerializedSizeProvider(&sample)();
  if (out.max_size < need) out.reserve(need);
  canonicalize(sample);
  std::memset(out.data, 0, need);
  return type.serialize(&sample, &out);
}

}  // namespace tauguard::record
