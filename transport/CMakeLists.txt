# dlc_transport: LCM + Boost.Asio event loop, channel names, private network namespaces and the
# LCM ping-pong measurement. The only library that links LCM.
file(GLOB DLC_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dlc_transport STATIC ${DLC_TRANSPORT_SOURCES})
target_link_libraries(dlc_transport PUBLIC dlc_lcmtypes PkgConfig::LCM Boost::headers Threads::Threads)
