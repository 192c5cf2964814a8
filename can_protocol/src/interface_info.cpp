#include "hilbench/can_protocol/interface_info.hpp"

#include <linux/can/netlink.h>
#include <linux/ethtool.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <linux/sockios.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace hilbench::can {
namespace {

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

std::string sys_error(const char* call, const std::string& name) {
    return std::string(call) + " on " + name + ": " + std::strerror(errno);
}

const char* state_name(std::uint32_t s) {
    switch (s) {
        case CAN_STATE_ERROR_ACTIVE: return "error-active";
        case CAN_STATE_ERROR_WARNING: return "error-warning";
        case CAN_STATE_ERROR_PASSIVE: return "error-passive";
        case CAN_STATE_BUS_OFF: return "bus-off";
        case CAN_STATE_STOPPED: return "stopped";
        case CAN_STATE_SLEEPING: return "sleeping";
        default: return "unknown";
    }
}

// rtnetlink attributes, walked without the kernel's casting macros: each is
// a 4-byte header (length, type), its payload, and padding to 4 bytes.
struct Attr {
    unsigned type;
    const unsigned char* data;
    std::size_t len;
};
constexpr std::size_t align4(std::size_t n) { return (n + 3u) & ~std::size_t{3}; }

template <class F>
void for_each_attr(const unsigned char* p, std::size_t len, F f) {
    std::size_t off = 0;
    while (off + sizeof(rtattr) <= len) {
        rtattr h{};
        std::memcpy(&h, p + off, sizeof h);
        if (h.rta_len < sizeof(rtattr) || off + h.rta_len > len) return;  // malformed: stop, never overrun
        f(Attr{h.rta_type, p + off + align4(sizeof(rtattr)), h.rta_len - align4(sizeof(rtattr))});
        off += align4(h.rta_len);
    }
}

template <class T>
bool attr_value(const Attr& a, T& out) {
    if (a.len < sizeof(T)) return false;
    std::memcpy(&out, a.data, sizeof(T));
    return true;
}

std::string attr_string(const Attr& a) {
    const auto* c = reinterpret_cast<const char*>(a.data);
    return std::string(c, strnlen(c, a.len));
}

void parse_can_data(const Attr& data, InterfaceInfo& info) {
    for_each_attr(data.data, data.len, [&info](const Attr& a) {
        switch (a.type) {
            case IFLA_CAN_STATE: {
                std::uint32_t st = 0;
                if (attr_value(a, st)) info.state = state_name(st);
                break;
            }
            case IFLA_CAN_BERR_COUNTER: {
                can_berr_counter c{};
                if (attr_value(a, c)) {
                    info.tx_error_counter = c.txerr;
                    info.rx_error_counter = c.rxerr;
                }
                break;
            }
            case IFLA_CAN_BITTIMING: {
                can_bittiming bt{};
                if (attr_value(a, bt) && bt.bitrate != 0) info.bitrate_bps = bt.bitrate;
                break;
            }
            case IFLA_CAN_RESTART_MS: {
                std::uint32_t ms = 0;
                if (attr_value(a, ms)) info.restart_ms = ms;
                break;
            }
            default: break;
        }
    });
}

void parse_linkinfo(const Attr& li, InterfaceInfo& info) {
    Attr data{0, nullptr, 0};
    for_each_attr(li.data, li.len, [&](const Attr& a) {
        if (a.type == IFLA_INFO_KIND) {
            info.kind = attr_string(a);
        } else if (a.type == IFLA_INFO_DATA) {
            data = a;
        } else if (a.type == IFLA_INFO_XSTATS) {
            can_device_stats st{};
            if (attr_value(a, st)) {
                info.bus_errors = st.bus_error;
                info.error_warning = st.error_warning;
                info.error_passive = st.error_passive;
                info.bus_off = st.bus_off;
                info.arbitration_lost = st.arbitration_lost;
                info.restarts = st.restarts;
            }
        }
    });
    if (data.data != nullptr && info.kind == "can") parse_can_data(data, info);
}

bool read_link(const std::string& name, unsigned index, InterfaceInfo& info, std::string& error) {
    Fd nl{::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE)};
    if (nl.fd < 0) {
        error = sys_error("socket(AF_NETLINK)", name);
        return false;
    }
    struct {
        nlmsghdr h;
        ifinfomsg i;
    } req{};
    req.h.nlmsg_len = sizeof req;
    req.h.nlmsg_type = RTM_GETLINK;
    req.h.nlmsg_flags = NLM_F_REQUEST;
    req.h.nlmsg_seq = 1;
    req.i.ifi_family = AF_UNSPEC;
    req.i.ifi_index = static_cast<int>(index);
    if (::send(nl.fd, &req, sizeof req, 0) != static_cast<ssize_t>(sizeof req)) {
        error = sys_error("send(RTM_GETLINK)", name);
        return false;
    }
    alignas(nlmsghdr) unsigned char buf[16384];
    ssize_t n = 0;
    do {
        n = ::recv(nl.fd, buf, sizeof buf, 0);
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
        error = sys_error("recv(RTM_GETLINK)", name);
        return false;
    }
    const auto len = static_cast<std::size_t>(n);
    std::size_t off = 0;
    while (off + sizeof(nlmsghdr) <= len) {
        nlmsghdr h{};
        std::memcpy(&h, buf + off, sizeof h);
        if (h.nlmsg_len < sizeof(nlmsghdr) || off + h.nlmsg_len > len) break;
        const unsigned char* body = buf + off + align4(sizeof(nlmsghdr));
        const std::size_t body_len = h.nlmsg_len - align4(sizeof(nlmsghdr));
        if (h.nlmsg_type == NLMSG_ERROR && body_len >= sizeof(nlmsgerr)) {
            nlmsgerr e{};
            std::memcpy(&e, body, sizeof e);
            errno = -e.error;
            error = sys_error("RTM_GETLINK", name);
            return false;
        }
        if (h.nlmsg_type == RTM_NEWLINK && body_len >= sizeof(ifinfomsg)) {
            ifinfomsg ifi{};
            std::memcpy(&ifi, body, sizeof ifi);
            info.up = (ifi.ifi_flags & IFF_UP) != 0;
            info.arphrd = ifi.ifi_type;
            for_each_attr(body + align4(sizeof(ifinfomsg)), body_len - align4(sizeof(ifinfomsg)), [&info](const Attr& a) {
                switch (a.type) {
                    case IFLA_MTU: attr_value(a, info.mtu); break;
                    case IFLA_TXQLEN: attr_value(a, info.tx_queue_len); break;
                    case IFLA_LINKINFO: parse_linkinfo(a, info); break;
                    case IFLA_STATS64: {
                        // The struct has grown over kernel versions: take
                        // what the kernel sent, if it reaches the fields used.
                        rtnl_link_stats64 st{};
                        if (a.len >= offsetof(rtnl_link_stats64, rx_over_errors) + sizeof st.rx_over_errors) {
                            std::memcpy(&st, a.data, a.len < sizeof st ? a.len : sizeof st);
                            info.tx_packets = st.tx_packets;
                            info.rx_packets = st.rx_packets;
                            info.tx_errors = st.tx_errors;
                            info.rx_errors = st.rx_errors;
                            info.tx_dropped = st.tx_dropped;
                            info.rx_dropped = st.rx_dropped;
                            info.rx_over_errors = st.rx_over_errors;
                        }
                        break;
                    }
                    default: break;
                }
            });
            return true;
        }
        off += align4(h.nlmsg_len);
    }
    error = "RTM_GETLINK on " + name + ": no link in the answer";
    return false;
}

void read_driver(const std::string& name, InterfaceInfo& info) {
    Fd s{::socket(AF_CAN, SOCK_RAW | SOCK_CLOEXEC, 1 /* CAN_RAW */)};
    if (s.fd < 0) return;
    ethtool_drvinfo d{};
    d.cmd = ETHTOOL_GDRVINFO;
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
    ifr.ifr_data = reinterpret_cast<char*>(&d);
    // EOPNOTSUPP: a netdev without a driver description (slcan, a line
    // discipline, has none); the driver stays "".
    if (::ioctl(s.fd, SIOCETHTOOL, &ifr) == 0) {
        info.driver.assign(d.driver, strnlen(d.driver, sizeof d.driver));
        info.bus.assign(d.bus_info, strnlen(d.bus_info, sizeof d.bus_info));
    }
}

}  // namespace

std::optional<InterfaceInfo> query_interface(const std::string& name, std::string& error) {
    if (name.empty() || name.size() >= IFNAMSIZ) {
        error = "bad interface name '" + name + "'";
        return std::nullopt;
    }
    const unsigned index = ::if_nametoindex(name.c_str());
    if (index == 0) {
        error = sys_error("if_nametoindex", name);
        return std::nullopt;
    }
    InterfaceInfo info;
    info.name = name;
    if (!read_link(name, index, info, error)) return std::nullopt;
    read_driver(name, info);
    return info;
}

}  // namespace hilbench::can
