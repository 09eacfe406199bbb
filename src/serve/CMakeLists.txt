# The network side (docs/serve.md): Boost.Beast/Asio and nlohmann-json are
# private and header-only, so nothing of them reaches a consumer of the layer.
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
lindelta_add_layer(serve
  SOURCES errors.cpp params.cpp call.cpp rpc.cpp outbox.cpp core.cpp builtins.cpp listen_address.cpp token.cpp
          static_files.cpp ws_session.cpp http_session.cpp server.cpp
  DEPS Threads::Threads
  PRIVATE_DEPS $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> fmt::fmt
  PACKAGES Threads fmt)
# Beast's string_view as std::string_view: headers, targets and fields pass straight to our code.
target_compile_definitions(lindelta_serve PRIVATE BOOST_BEAST_USE_STD_STRING_VIEW)
