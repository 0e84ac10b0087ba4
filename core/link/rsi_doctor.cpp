#include "core/link/rsi_doctor.hpp"
#include "core/link/rsi_protocol.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <thread>

#include "core/common/error.hpp"
#include "core/link/udp_socket.hpp"

namespace hg {
namespace {

using Clock = std::chrono::steady_clock;

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

/// The element whose tag holds byte `offset` of `text` ("" when none).
std::string elementAt(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::size_t open = text.rfind('<', offset == text.size() ? offset : offset);
  if (open == std::string_view::npos) return {};
  std::size_t i = open + 1;
  if (i < text.size() && text[i] == '/') ++i;
  std::size_t end = i;
  while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) ||
                               text[end] == '_' || text[end] == '.' || text[end] == ':'))
    ++end;
  return std::string(text.substr(i, end - i));
}

/// The root's child elements of a well-formed packet, in order.
std::vector<std::string> childElements(std::string_view text) {
  std::vector<std::string> names;
  std::size_t pos = text.find('>');
  int depth = 0;
  while (pos != std::string_view::npos && pos < text.size()) {
    const std::size_t open = text.find('<', pos);
    if (open == std::string_view::npos) break;
    if (text.substr(open, 4) == "<!--") {
      pos = text.find("-->", open);
      continue;
    }
    const std::size_t close = text.find('>', open);
    if (close == std::string_view::npos) break;
    if (text[open + 1] == '/') {
      if (depth-- == 0) break;  // the root's end tag
    } else {
      if (depth == 0) names.push_back(elementAt(text, open + 1));
      if (text[close - 1] != '/') ++depth;
    }
    pos = close + 1;
  }
  return names;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? ", <" : "<") + names[i] + ">";
  return text;
}

std::string cycleText(double mean_ms) {
  if (mean_ms >= 3.0 && mean_ms <= 6.0) return "4 ms";
  if (mean_ms >= 9.0 && mean_ms <= 16.0) return "12 ms";
  return fixed(mean_ms, 1) + " ms";
}

}  // namespace

std::vector<LocalAddress> localIpv4Addresses() {
  std::vector<LocalAddress> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) == nullptr) continue;
    out.push_back({a->ifa_name ? a->ifa_name : "", text});
  }
  freeifaddrs(list);
  return out;
}

Result<void> validateRsiDoctorSettings(const RsiDoctorSettings& s) {
  if (s.port < 1 || s.port > 65535)
    return invalid("port", "port = " + std::to_string(s.port) + " must be in 1..65535");
  if (!(s.duration_s > 0.0 && s.duration_s <= 3600.0))
    return invalid("duration_s", "duration_s = " + seconds(s.duration_s) + " must be in (0, 3600]");
  if (!rsi::isValidSenType(s.config ? s.config->sen_type : s.sen_type))
    return invalid("sen_type", "sen_type must be 1-32 letters, digits or '_'");
  if (!(s.late_tolerance >= 0.0 && s.late_tolerance < 1.0))
    return invalid("late_tolerance", "late_tolerance must be in [0, 1)");
  return ok();
}

Result<RsiDoctorReport> runRsiDoctor(const RsiDoctorSettings& settings, const KinematicModel& model,
                                     const std::atomic<bool>* stop) {
  if (const Result<void> problem = validateRsiDoctorSettings(settings); !problem)
    throw LoadError("", 0, "RSI doctor", problem.error().text());
  RsiDoctorObservation o;
  UdpSocket socket;
  if (Result<void> bound = socket.bind(settings.bind_address, settings.port,
                                       /*kernel_timestamps=*/true);
      !bound)
    return bound.error();
  const std::string sen_type = settings.config ? settings.config->sen_type : settings.sen_type;
  std::array<char, rsi::kMaxDatagramBytes + 1> buffer{};
  std::array<char, rsi::kMaxAnswerBytes> answer{};
  const Clock::time_point t0 = Clock::now();
  const Clock::time_point end = t0 + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(settings.duration_s));
  Clock::time_point last{};
  bool have_last = false;
  while (true) {
    const Clock::time_point now = Clock::now();
    if (now >= end || (stop != nullptr && stop->load(std::memory_order_relaxed))) break;
    const double wait = std::min(0.05, std::chrono::duration<double>(end - now).count());
    const UdpReceive in = socket.receive(buffer, wait);
    if (in.status == UdpStatus::Error) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (in.status != UdpStatus::Ok) continue;
    const Clock::time_point arrived = Clock::now();
    const std::string_view datagram(buffer.data(), in.size);
    const rsi::RobotPacketParse parsed = rsi::parseRobotPacket(datagram);
    // Answer first: a zero correction with the echoed IPOC, within the cycle.
    const std::optional<std::uint64_t> ipoc = parsed.status == rsi::ParseStatus::Ok
                                                  ? std::optional(parsed.packet.ipoc)
                                                  : rsi::salvageIpoc(datagram);
    if (ipoc) {
      rsi::SensorAnswer zero;
      zero.type = sen_type;
      zero.ipoc = *ipoc;
      if (const std::size_t size = rsi::formatSensorAnswer(zero, answer);
          size > 0 && socket.sendTo(std::span<const char>(answer.data(), size), in.from)) {
        ++o.answers;
        // From the kernel's arrival stamp when there is one: it includes this PC's wake-up.
        double took = std::chrono::duration<double>(Clock::now() - arrived).count();
        if (in.kernel_stamp_ns > 0) {
          const auto wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
          took = std::max(took, static_cast<double>(wall - in.kernel_stamp_ns) * 1e-9);
        }
        o.answer_s.push_back(took);
      }
    }
    // Then the facts.
    ++o.packets;
    const std::string sender = toString(in.from);
    auto known = std::find_if(o.senders.begin(), o.senders.end(),
                              [&](const auto& s) { return s.first == sender; });
    if (known == o.senders.end())
      o.senders.emplace_back(sender, 1);
    else
      ++known->second;
    if (have_last) o.intervals_s.push_back(std::chrono::duration<double>(arrived - last).count());
    last = arrived;
    have_last = true;
    o.last_packet_s = std::chrono::duration<double>(arrived - t0).count();
    if (parsed.status != rsi::ParseStatus::Ok) {
      if (o.malformed++ == 0) {
        o.first_malformed = o.packets;
        o.malformed_status = rsi::toString(parsed.status);
        o.malformed_byte = parsed.offset;
        o.malformed_element = parsed.status == rsi::ParseStatus::BinaryGarbage
                                  ? std::string()
                                  : elementAt(datagram, parsed.offset);
      }
      continue;
    }
    if (o.elements.empty()) o.elements = childElements(datagram);
    const rsi::RobotPacket& p = parsed.packet;
    if (!p.has_actual) {
      ++o.without_aipos;
    } else {
      o.has_axes = true;
      o.axes_deg = p.actual_deg;
    }
    if (p.has_delay) {
      if (!o.has_delay)
        o.first_delay = p.delay;
      else if (p.delay > o.last_delay)
        ++o.delay_rises;
      o.has_delay = true;
      o.last_delay = p.delay;
    }
  }
  o.duration_s = std::chrono::duration<double>(Clock::now() - t0).count();
  RsiDoctorReport report = diagnoseRsi(o, settings, model, localIpv4Addresses());
  return report;
}

RsiDoctorReport diagnoseRsi(const RsiDoctorObservation& o, const RsiDoctorSettings& s,
                            const KinematicModel& model,
                            const std::vector<LocalAddress>& local_addresses) {
  RsiDoctorReport r;
  r.observed = o;
  r.local_addresses = local_addresses;
  r.listen = s.bind_address + ":" + std::to_string(s.port);
  const auto problem = [&](const std::string& text) { r.problems.push_back(text); };
  auto& details = r.details;
  std::string addresses;
  for (const LocalAddress& a : local_addresses)
    addresses += (addresses.empty() ? "" : ", ") + a.address + " (" + a.interface_name + ")";
  if (s.config) {
    const std::string& ip = s.config->ip_number;
    r.config_address_is_local = std::any_of(local_addresses.begin(), local_addresses.end(),
                                            [&](const LocalAddress& a) { return a.address == ip; });
    details.push_back("configuration: the controller sends to " + ip + ":" +
                      std::to_string(s.config->port) + ", SENTYPE " + s.config->sen_type);
  }
  details.push_back("this PC's addresses: " + (addresses.empty() ? "none" : addresses));

  // Cycle and answer times.
  if (!o.intervals_s.empty()) {
    const double n = static_cast<double>(o.intervals_s.size());
    const double mean = std::accumulate(o.intervals_s.begin(), o.intervals_s.end(), 0.0) / n;
    double variance = 0.0;
    for (const double dt : o.intervals_s) variance += (dt - mean) * (dt - mean);
    r.cycle_mean_ms = mean * 1e3;
    r.cycle_jitter_ms = std::sqrt(variance / n) * 1e3;
    r.cycle_min_ms = *std::min_element(o.intervals_s.begin(), o.intervals_s.end()) * 1e3;
    r.cycle_max_ms = *std::max_element(o.intervals_s.begin(), o.intervals_s.end()) * 1e3;
    details.push_back("cycle: " + fixed(r.cycle_mean_ms, 3) + " ms mean, jitter " +
                      fixed(r.cycle_jitter_ms, 3) + " ms (standard deviation), " +
                      fixed(r.cycle_min_ms, 2) + " ... " + fixed(r.cycle_max_ms, 2) + " ms");
  }
  const double cycle_s = r.cycle_mean_ms > 0 ? r.cycle_mean_ms * 1e-3 : 0.004;
  const std::string cycle = r.cycle_mean_ms > 0 ? cycleText(r.cycle_mean_ms) : "4 ms";
  std::uint64_t slow_answers = 0;
  for (const double a : o.answer_s) {
    r.answer_max_us = std::max(r.answer_max_us, a * 1e6);
    if (a > cycle_s) ++slow_answers;  // after the next packet left: late by this PC's clock
  }
  if (o.packets > 0)
    details.push_back(std::to_string(o.packets) + " packets, " + std::to_string(o.answers) +
                      " answered (zero correction), slowest answer " + fixed(r.answer_max_us, 0) +
                      " us");

  // 1. Silence.
  if (o.packets == 0) {
    const std::string head =
        "nothing arrived on " + r.listen + " within " + seconds(s.duration_s) + " s; ";
    if (!s.config) {
      problem(head + "check that the controller's IP_NUMBER is an address of this PC (" +
              (addresses.empty() ? "none" : addresses) + ") and its PORT is " +
              std::to_string(s.port) +
              "; then a firewall or the wrong network card is the next suspect");
    } else if (s.config->port != s.port) {
      problem(head + "the configuration's PORT is " + std::to_string(s.config->port) + ", not " +
              std::to_string(s.port));
    } else if (s.bind_address != "0.0.0.0" && s.bind_address != s.config->ip_number) {
      problem(head + "the configuration's IP_NUMBER is " + s.config->ip_number +
              ", but this listens on " + s.bind_address);
    } else if (*r.config_address_is_local) {
      problem(head + "this PC has the configured IP_NUMBER " + s.config->ip_number +
              ", so a firewall or the wrong network card is the next suspect");
    } else {
      problem(head + "no network card of this PC has the configured IP_NUMBER " +
              s.config->ip_number +
              ": give the card wired to the controller's RSI port that address");
    }
  }
  // 2. Not RSI XML.
  if (o.malformed > 0) {
    problem("the controller's packets are not valid RSI XML: " + o.malformed_status + " at byte " +
            std::to_string(o.malformed_byte) +
            (o.malformed_element.empty() ? "" : " in <" + o.malformed_element + ">"));
    details.push_back(std::to_string(o.malformed) + " of " + std::to_string(o.packets) +
                      " packets not valid, the first was packet " +
                      std::to_string(o.first_malformed));
  }
  // 3. More than one sender.
  if (o.senders.size() > 1) {
    problem("packets came from " + std::to_string(o.senders.size()) +
            " senders (address or port): only one controller may send to this port; another "
            "program sends to it, or the controller restarted its RSI context");
  }
  for (const auto& [sender, packets] : o.senders)
    details.push_back("from " + sender + ": " + std::to_string(packets) + " packets");
  // 4. No AIPos.
  if (o.without_aipos > 0)
    problem(
        "the controller's packets carry no <AIPos> (the actual axis angles): add DEF_AIPos "
        "to the SEND elements of its ETHERNET configuration");
  // 5. Elements against the configuration.
  if (s.config && !o.elements.empty()) {
    std::vector<std::string> listed;
    for (const RsiPacketElement& e : sentElements(*s.config)) listed.push_back(e.name);
    for (const std::string& e : o.elements)
      if (e != "IPOC" && std::find(listed.begin(), listed.end(), e) == listed.end())
        r.unlisted_elements.push_back(e);
    for (const std::string& e : listed)
      if (std::find(o.elements.begin(), o.elements.end(), e) == o.elements.end())
        r.missing_elements.push_back(e);
    if (!r.unlisted_elements.empty() || !r.missing_elements.empty()) {
      std::string text = "the controller's packets differ from the configuration: ";
      if (!r.unlisted_elements.empty())
        text += "it sends " + joinNames(r.unlisted_elements) + ", which the file does not list";
      if (!r.unlisted_elements.empty() && !r.missing_elements.empty()) text += "; ";
      if (!r.missing_elements.empty())
        text += "the file lists " + joinNames(r.missing_elements) + ", which it does not send";
      problem(text + ": the controller uses another ETHERNET configuration");
    }
  }
  if (!o.elements.empty()) details.push_back("elements: " + joinNames(o.elements));
  // 6. The Delay counter: rejected or late answers.
  if (o.has_delay) {
    const std::uint64_t rise = o.last_delay - o.first_delay;
    details.push_back("the controller's Delay counter went from " + std::to_string(o.first_delay) +
                      " to " + std::to_string(o.last_delay) + " (rose on " +
                      std::to_string(o.delay_rises) + " packets)");
    const double packets = static_cast<double>(std::max<std::uint64_t>(o.packets, 2) - 1);
    const bool tolerated =
        static_cast<double>(o.delay_rises) <= std::max(2.0, s.late_tolerance * packets);
    if (rise > 0 && o.delay_rises >= 3 && static_cast<double>(o.delay_rises) >= 0.9 * packets) {
      problem(
          "the controller rejects every answer: its Delay counter rose with each packet "
          "although this PC answered within the cycle; its SENTYPE is probably not '" +
          (s.config ? s.config->sen_type : s.sen_type) +
          "' (the Type of the answers), or it reads other elements than AK.A1 ... AK.A6");
    } else if (rise > 0 && !tolerated) {
      // This PC is the cause when its own late answers explain half the counter's rises.
      if (2 * slow_answers >= o.delay_rises)
        problem(
            "the controller counts late answers (its Delay counter rose) and this PC "
            "itself answered enough packets after the " +
            cycle +
            " cycle to explain them: this PC is too busy; close other programs or use a "
            "real-time kernel");
      else
        problem(
            "the controller counts late answers (its Delay counter rose) although this PC "
            "answered in time (cycle " +
            cycle +
            "): the answers are delayed on the way (a switch or another network card in "
            "between, or this PC's network load)");
    }
    if (o.packets > 0 && o.duration_s - o.last_packet_s > 0.5)
      details.push_back("the controller stopped sending " +
                        fixed(o.duration_s - o.last_packet_s, 1) +
                        " s before the end (RSI_OFF, or RSI stopped: after more late answers "
                        "than its Timeout, or on a limit)");
  } else if (o.packets > o.malformed) {
    details.push_back("the packets carry no <Delay>: add DEF_Delay to see late answers");
  }
  // 7. The pose against the model's limits.
  if (o.has_axes && model.dof() == rsi::kAxisCount) {
    bool within = true;
    std::string outside, axes = "axes (deg):";
    int closest = 0;
    for (int i = 0; i < rsi::kAxisCount; ++i) {
      const double q =
          (o.axes_deg[i] - s.mapping.offset_deg[i]) / s.mapping.sign[i] / rsi::kDegPerRad;
      const double lower = model.lower[i] * rsi::kDegPerRad,
                   upper = model.upper[i] * rsi::kDegPerRad;
      const double q_deg = q * rsi::kDegPerRad;
      r.limit_margin_deg[i] = std::min(q_deg - lower, upper - q_deg);
      if (r.limit_margin_deg[i] < r.limit_margin_deg[closest]) closest = i;
      axes += " A" + std::to_string(i + 1) + " " + fixed(o.axes_deg[i], 3);
      if (r.limit_margin_deg[i] < 0 && within) {
        within = false;
        outside = "A" + std::to_string(i + 1) + " = " + fixed(o.axes_deg[i], 3) + " deg (limits " +
                  fixed(lower, 1) + " ... " + fixed(upper, 1) + " deg)";
      }
    }
    r.within_limits = within;
    details.push_back(axes);
    details.push_back("closest to a limit: A" + std::to_string(closest + 1) + ", " +
                      fixed(r.limit_margin_deg[closest], 3) + " deg");
    if (!within)
      problem("the controller's axes lie outside the model's joint limits: " + outside +
              "; is MODEL the robot on this controller?");
  }

  r.ok = r.problems.empty();
  r.verdict = r.ok ? "all good: the controller sends every " + cycle +
                         " and takes the answers; its axes lie within the model's limits"
                   : r.problems.front();
  return r;
}

}  // namespace hg
