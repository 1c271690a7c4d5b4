// The libav functions the render layer calls (encoder.cpp, decoder.cpp), as a table loaded at
// run time from the libav libraries the build found (render/shared_library.h says why they are
// not linked). Include this instead of the libav headers: every function below is a macro for
// its table entry, so calls read as plain libav. Call load() before the first of them; the MP4
// writer and reader do so in their constructors.
// A libav function that is not listed here has no definition to link against: add it to the
// list, under the library that exports it.
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/error.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

// X(library, name) for every function in the table: library is avutil, avcodec, avformat or
// swresample (lib<library>.so.N exports name).
#define GESTURELAB_LIBAV_FUNCTIONS(X)         \
  X(avutil, av_channel_layout_copy)           \
  X(avutil, av_compare_ts)                    \
  X(avutil, av_dict_free)                     \
  X(avutil, av_dict_set)                      \
  X(avutil, av_frame_alloc)                   \
  X(avutil, av_frame_free)                    \
  X(avutil, av_frame_get_buffer)              \
  X(avutil, av_frame_make_writable)           \
  X(avutil, av_frame_unref)                   \
  X(avutil, av_log_get_level)                 \
  X(avutil, av_log_set_level)                 \
  X(avutil, av_opt_set)                       \
  X(avutil, av_rescale_rnd)                   \
  X(avutil, av_strerror)                      \
  X(avcodec, av_packet_alloc)                 \
  X(avcodec, av_packet_free)                  \
  X(avcodec, av_packet_move_ref)              \
  X(avcodec, av_packet_rescale_ts)            \
  X(avcodec, av_packet_unref)                 \
  X(avcodec, avcodec_alloc_context3)          \
  X(avcodec, avcodec_find_encoder_by_name)    \
  X(avcodec, avcodec_free_context)            \
  X(avcodec, avcodec_open2)                   \
  X(avcodec, avcodec_parameters_from_context) \
  X(avcodec, avcodec_parameters_to_context)   \
  X(avcodec, avcodec_receive_frame)           \
  X(avcodec, avcodec_receive_packet)          \
  X(avcodec, avcodec_send_frame)              \
  X(avcodec, avcodec_send_packet)             \
  X(avformat, av_find_best_stream)            \
  X(avformat, av_interleaved_write_frame)     \
  X(avformat, av_read_frame)                  \
  X(avformat, av_write_trailer)               \
  X(avformat, avformat_alloc_output_context2) \
  X(avformat, avformat_close_input)           \
  X(avformat, avformat_find_stream_info)      \
  X(avformat, avformat_free_context)          \
  X(avformat, avformat_new_stream)            \
  X(avformat, avformat_open_input)            \
  X(avformat, avformat_write_header)          \
  X(avformat, avio_closep)                    \
  X(avformat, avio_open)                      \
  X(swresample, swr_alloc_set_opts2)          \
  X(swresample, swr_convert)                  \
  X(swresample, swr_free)                     \
  X(swresample, swr_get_out_samples)          \
  X(swresample, swr_init)

namespace gesturelab::render::libav_api {

#define GESTURELAB_LIBAV_DECLARE(library, name) extern decltype(&::name) name;
GESTURELAB_LIBAV_FUNCTIONS(GESTURELAB_LIBAV_DECLARE)
#undef GESTURELAB_LIBAV_DECLARE

// Loads the libraries and fills the table, once per process (thread-safe; later calls return at
// once). Throws RenderError (subject "libav") when a library or a function cannot be loaded;
// the next call tries again.
void load();

}  // namespace gesturelab::render::libav_api

// libav_api.cpp defines the table under the real names.
#ifndef GESTURELAB_LIBAV_API_IMPLEMENTATION
#define av_channel_layout_copy ::gesturelab::render::libav_api::av_channel_layout_copy
#define av_compare_ts ::gesturelab::render::libav_api::av_compare_ts
#define av_dict_free ::gesturelab::render::libav_api::av_dict_free
#define av_dict_set ::gesturelab::render::libav_api::av_dict_set
#define av_frame_alloc ::gesturelab::render::libav_api::av_frame_alloc
#define av_frame_free ::gesturelab::render::libav_api::av_frame_free
#define av_frame_get_buffer ::gesturelab::render::libav_api::av_frame_get_buffer
#define av_frame_make_writable ::gesturelab::render::libav_api::av_frame_make_writable
#define av_frame_unref ::gesturelab::render::libav_api::av_frame_unref
#define av_log_get_level ::gesturelab::render::libav_api::av_log_get_level
#define av_log_set_level ::gesturelab::render::libav_api::av_log_set_level
#define av_opt_set ::gesturelab::render::libav_api::av_opt_set
#define av_rescale_rnd ::gesturelab::render::libav_api::av_rescale_rnd
#define av_strerror ::gesturelab::render::libav_api::av_strerror
#define av_packet_alloc ::gesturelab::render::libav_api::av_packet_alloc
#define av_packet_free ::gesturelab::render::libav_api::av_packet_free
#define av_packet_move_ref ::gesturelab::render::libav_api::av_packet_move_ref
#define av_packet_rescale_ts ::gesturelab::render::libav_api::av_packet_rescale_ts
#define av_packet_unref ::gesturelab::render::libav_api::av_packet_unref
#define avcodec_alloc_context3 ::gesturelab::render::libav_api::avcodec_alloc_context3
#define avcodec_find_encoder_by_name ::gesturelab::render::libav_api::avcodec_find_encoder_by_name
#define avcodec_free_context ::gesturelab::render::libav_api::avcodec_free_context
#define avcodec_open2 ::gesturelab::render::libav_api::avcodec_open2
#define avcodec_parameters_from_context \
  ::gesturelab::render::libav_api::avcodec_parameters_from_context
#define avcodec_parameters_to_context ::gesturelab::render::libav_api::avcodec_parameters_to_context
#define avcodec_receive_frame ::gesturelab::render::libav_api::avcodec_receive_frame
#define avcodec_receive_packet ::gesturelab::render::libav_api::avcodec_receive_packet
#define avcodec_send_frame ::gesturelab::render::libav_api::avcodec_send_frame
#define avcodec_send_packet ::gesturelab::render::libav_api::avcodec_send_packet
#define av_find_best_stream ::gesturelab::render::libav_api::av_find_best_stream
#define av_interleaved_write_frame ::gesturelab::render::libav_api::av_interleaved_write_frame
#define av_read_frame ::gesturelab::render::libav_api::av_read_frame
#define av_write_trailer ::gesturelab::render::libav_api::av_write_trailer
#define avformat_alloc_output_context2 \
  ::gesturelab::render::libav_api::avformat_alloc_output_context2
#define avformat_close_input ::gesturelab::render::libav_api::avformat_close_input
#define avformat_find_stream_info ::gesturelab::render::libav_api::avformat_find_stream_info
#define avformat_free_context ::gesturelab::render::libav_api::avformat_free_context
#define avformat_new_stream ::gesturelab::render::libav_api::avformat_new_stream
#define avformat_open_input ::gesturelab::render::libav_api::avformat_open_input
#define avformat_write_header ::gesturelab::render::libav_api::avformat_write_header
#define avio_closep ::gesturelab::render::libav_api::avio_closep
#define avio_open ::gesturelab::render::libav_api::avio_open
#define swr_alloc_set_opts2 ::gesturelab::render::libav_api::swr_alloc_set_opts2
#define swr_convert ::gesturelab::render::libav_api::swr_convert
#define swr_free ::gesturelab::render::libav_api::swr_free
#define swr_get_out_samples ::gesturelab::render::libav_api::swr_get_out_samples
#define swr_init ::gesturelab::render::libav_api::swr_init
#endif
