#include <gtest/gtest.h>

#include "ncs_compensation/loop/command_watch.h"

namespace ncs {
namespace {

TEST(CommandSubscriberWatch, NothingIsLostBeforeTheFirstSubscriber) {
  CommandSubscriberWatch w(1.0);
  EXPECT_FALSE(w.update(0, 0.0));
  EXPECT_FALSE(w.update(0, 100.0));  // the plant is still starting
  EXPECT_FALSE(w.lost());
  EXPECT_EQ(w.losses(), 0u);
}

TEST(CommandSubscriberWatch, LostAfterTheTimeoutWithoutSubscriberBackAtTheNext) {
  CommandSubscriberWatch w(1.0);
  EXPECT_FALSE(w.update(1, 0.0));
  EXPECT_FALSE(w.update(0, 0.5));  // gone at 0.5
  EXPECT_FALSE(w.update(0, 1.4));
  EXPECT_DOUBLE_EQ(w.silentForS(), 0.9);
  EXPECT_FALSE(w.lost());
  EXPECT_TRUE(w.update(0, 1.5));  // 1 s without: lost, reported once
  EXPECT_TRUE(w.lost());
  EXPECT_FALSE(w.update(0, 9.0));
  EXPECT_EQ(w.losses(), 1u);
  EXPECT_TRUE(w.update(2, 9.1));  // back
  EXPECT_FALSE(w.lost());
  EXPECT_EQ(w.silentForS(), 0.0);
  // A gap shorter than the timeout is no loss; the next long one is counted again.
  EXPECT_FALSE(w.update(0, 10.0));
  EXPECT_FALSE(w.update(1, 10.9));
  EXPECT_FALSE(w.update(0, 11.0));
  EXPECT_TRUE(w.update(0, 12.0));
  EXPECT_EQ(w.losses(), 2u);
}

}  // namespace
}  // namespace ncs
