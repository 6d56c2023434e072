// Which joint-state feed the live view shows. ROS 2 topics know no partition: two deployments on
// one domain in one ROS 2 namespace put two feeds of the arm on one topic. The simulator names
// its feed's writer in its status record, which is in the deployment's partition; once that is
// heard, only that writer's states are shown. Until then (the feed's first states can come
// before the first status) the first writer heard is shown, and left if the status names another.
#pragma once

#include <cstdint>

namespace jb::view {

class FeedChoice {
 public:
  /// The deployment's own feed writer, as its simulator's status names it.
  void own(std::uint64_t writer) {
    if (own_ == writer) return;
    own_ = writer;
    if (shown_ != 0 && shown_ != writer) switched_ = true;
    shown_ = writer;
  }
  /// Whether a state from `writer` is shown; one that is not is another deployment's.
  bool shows(std::uint64_t writer) {
    if (shown_ == 0 && own_ == 0) shown_ = writer;
    if (writer == shown_) return true;
    other_ = true;
    return false;
  }
  /// A feed other than the one shown was heard.
  bool other_heard() const { return other_ || switched_; }
  /// The feed shown first was another deployment's: the view left it once the status said so.
  bool switched() const { return switched_; }
  /// The status has named the feed (the choice is sure).
  bool known() const { return own_ != 0; }

 private:
  std::uint64_t own_ = 0;    ///< from the status (0: not heard yet)
  std::uint64_t shown_ = 0;  ///< the writer whose states are shown (0: none yet)
  bool other_ = false, switched_ = false;
};

}  // namespace jb::view
