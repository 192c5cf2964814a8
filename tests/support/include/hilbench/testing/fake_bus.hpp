#pragma once
// A fake CAN transport for unit tests: it records every frame sent, and
// serves the frames put in its inbox, in order (a timeout when it is empty,
// at once: a test never waits on it). `on_send`, when set, sees each sent
// frame and may answer by pushing to the inbox, as a scripted controller.
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "hilbench/can_protocol/transport.hpp"

namespace hilbench::testing {

class RecordingBus final : public can::Transport {
public:
    can::TransportStatus send(const can::Frame& f) override {
        if (fail_sends) return can::TransportStatus::kSystemError;
        sent.push_back(f);
        if (on_send) on_send(f, inbox);
        return can::TransportStatus::kOk;
    }
    can::TransportStatus receive(can::Frame& f, can::RxMeta& m, std::chrono::microseconds) override {
        ++receives;
        if (inbox.empty()) return can::TransportStatus::kTimeout;
        f = inbox.front();
        m = can::RxMeta{};
        inbox.pop_front();
        return can::TransportStatus::kOk;
    }
    [[nodiscard]] const std::string& last_error() const override { return err; }
    [[nodiscard]] const std::string& name() const override { return nm; }
    std::vector<can::Frame> sent;
    std::deque<can::Frame> inbox;
    std::function<void(const can::Frame&, std::deque<can::Frame>&)> on_send;
    bool fail_sends = false;
    long receives = 0;
    std::string err = "fake failure", nm = "fake0";
};

}  // namespace hilbench::testing
