// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The viewer server over real sockets on 127.0.0.1: the page and three.js over HTTP, the scene's
// changes over a WebSocket (Boost.Beast's client), a taken port refused with a clear error.
#include "motionslam/viewer/server.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "motionslam/core/error.h"

namespace motionslam {
namespace viewer {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

std::string http_get(int port, const std::string& target, int* status) {
  net::io_context ioc;
  beast::tcp_stream s(ioc);
  s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1");
  http::write(s, req);
  beast::flat_buffer buf;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 * 1024 * 1024);
  http::read(s, buf, parser);
  *status = static_cast<int>(parser.get().result_int());
  return parser.get().body();
}

class WsClient {
 public:
  explicit WsClient(int port) : ws_(ioc_) {
    tcp::endpoint ep(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port));
    beast::get_lowest_layer(ws_).connect(ep);
    ws_.handshake("127.0.0.1", "/ws");
  }
  std::string next() {
    beast::flat_buffer b;
    ws_.read(b);
    EXPECT_TRUE(ws_.got_binary());
    return beast::buffers_to_string(b.data());
  }
  void close() { ws_.close(websocket::close_code::normal); }

 private:
  net::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_;
};

ServerOptions options() {
  ServerOptions o;
  o.port = 0;
  o.document_root = default_page_dir();
  return o;
}

TEST(ViewerServer, ServesThePageAndThreeJs) {
  Scene scene;
  Server server(scene, options());
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  int status = 0;
  EXPECT_NE(http_get(server.port(), "/", &status).find("viewer.js"), std::string::npos);
  EXPECT_EQ(status, 200);
  EXPECT_NE(http_get(server.port(), "/viewer.js?x=1", &status).find("MSV"), std::string::npos);
  EXPECT_EQ(status, 200);
  EXPECT_GT(http_get(server.port(), "/three/three.min.js", &status).size(), 100000u);
  EXPECT_EQ(status, 200);
  http_get(server.port(), "/three/nothing.js", &status);
  EXPECT_EQ(status, 404);
  http_get(server.port(), "/../../etc/passwd", &status);
  EXPECT_EQ(status, 404) << "nothing outside the page folder";
}

TEST(ViewerServer, PushesTheSceneAndThenOnlyItsChanges) {
  Scene scene;
  MapView m;
  m.point_ids = {1, 2};
  m.point_xyz = {{0, 0, 1}, {0, 0, 2}};
  scene.set_map(m);
  Server server(scene, options());
  WsClient c(server.port());
  server.notify();
  {
    const auto secs = decode_sections(c.next());
    ASSERT_FALSE(secs.empty());
    EXPECT_EQ(secs.front().first, SectionType::Reset);
  }
  m.point_ids.push_back(3);
  m.point_xyz.emplace_back(0, 0, 3);
  scene.set_map(m);
  server.notify();
  {
    const auto secs = decode_sections(c.next());
    bool one_point = false;
    for (const auto& [t, p] : secs) {
      EXPECT_NE(t, SectionType::Reset);
      if (t == SectionType::PointsUpsert) one_point = p.size() == 4 + 4 + 12 + 3;
    }
    EXPECT_TRUE(one_point) << "the change alone: one point";
  }
  EXPECT_EQ(server.stats().clients_now, 1u);
  EXPECT_EQ(server.stats().clients_connected, 1u);
  // The server counts a write when it completes, which may be just after the client read it.
  for (int i = 0; i < 200 && server.stats().updates_sent < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(server.stats().updates_sent, 2u);
  c.close();
}

TEST(ViewerServer, AClientThatDoesNotReadNeverBlocksTheProducer) {
  Scene scene;
  Server server(scene, options());
  MapView m;
  for (uint64_t i = 0; i < 20000; ++i) {  // about 0.5 MB a full update
    m.point_ids.push_back(i);
    m.point_xyz.emplace_back(static_cast<float>(i), 0, 1);
  }
  WsClient stalled(server.port());  // connected, never reads
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 100; ++k) {
    m.point_xyz[0].x() = static_cast<float>(k);
    scene.set_map(m);
    server.notify();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // 100 changes of a 20000-point map; were the producer waiting for the socket it would stall
  // on the first full send buffer. The bound is generous: the work itself is a few ms a change.
  EXPECT_LT(s, 20.0);
  // Changes are merged, not queued one update each: at most MaxRateHz (30) updates a second.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LE(static_cast<double>(server.stats().updates_sent), 3 + (s + 0.3) * 30);
  EXPECT_LT(server.stats().updates_sent, 100u);
}

TEST(ViewerServer, TakenPortIsAClearError) {
  Scene scene;
  Server first(scene, options());
  ServerOptions o = options();
  o.port = first.port();
  try {
    Server second(scene, o);
    FAIL() << "a second server on the same port";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(first.port())), std::string::npos)
        << e.what();
  }
}

TEST(ViewerServer, BadOptionsNameTheField) {
  ServerOptions o = options();
  o.port = 70000;
  EXPECT_THROW(o.validate(), Error);
  o = options();
  o.document_root = "/nonexistent";
  EXPECT_THROW(o.validate(), Error);
  o = options();
  o.bind = "not-an-address";
  EXPECT_THROW(Server(Scene(), o), Error);
}

}  // namespace
}  // namespace viewer
}  // namespace motionslam
