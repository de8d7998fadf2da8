#include "cfgail/viz/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <string>

#include "cfgail/core/error.h"

namespace cfgail::viz {
namespace {

// FFmpeg's text for an error code
std::string AvReason(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof(text));
  return text;
}

// throws Error "<path>: <what> failed (<reason>)" when code < 0
void Check(int code, const std::filesystem::path& path, const char* what) {
  if (code < 0) throw Error(path.string() + ": " + what + " failed (" + AvReason(code) + ")");
}

// FFmpeg logs only its errors (libx264 would print its settings on every file)
void QuietLogs() { av_log_set_level(AV_LOG_ERROR); }

// a decoded frame of any pixel format as RGB
Frame ToRgb(const AVFrame& decoded, const std::filesystem::path& path) {
  Frame rgb{decoded.width, decoded.height,
            std::vector<uint8_t>(static_cast<size_t>(decoded.width) * decoded.height * 3)};
  SwsContext* convert = sws_getContext(
      decoded.width, decoded.height, static_cast<AVPixelFormat>(decoded.format), decoded.width,
      decoded.height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!convert) throw Error(path.string() + ": cannot convert its frames to RGB");
  uint8_t* planes[1] = {rgb.rgb.data()};
  const int strides[1] = {3 * decoded.width};
  sws_scale(convert, decoded.data, decoded.linesize, 0, decoded.height, planes, strides);
  sws_freeContext(convert);
  return rgb;
}

}  // namespace

struct VideoWriter::Impl {
  std::filesystem::path path;
  int width, height, frames = 0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* convert = nullptr;
  AVFrame* yuv = nullptr;
  AVPacket* packet = nullptr;

  ~Impl() {
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
    avcodec_free_context(&codec);
    sws_freeContext(convert);
    av_frame_free(&yuv);
    av_packet_free(&packet);
  }

  // hands `frame` (null: flush) to the encoder and writes every packet it returns
  void Encode(const AVFrame* frame) {
    Check(avcodec_send_frame(codec, frame), path, "encoding a frame");
    while (true) {
      const int got = avcodec_receive_packet(codec, packet);
      if (got == AVERROR(EAGAIN) || got == AVERROR_EOF) return;
      Check(got, path, "encoding a frame");
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      Check(av_interleaved_write_frame(format, packet), path, "writing a frame");
    }
  }
};

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height, int fps)
    : impl_(std::make_unique<Impl>()) {
  QuietLogs();
  Impl& w = *impl_;
  w.path = path;
  w.width = width;
  w.height = height;
  // the MP4 container and its H.264 stream
  Check(avformat_alloc_output_context2(&w.format, nullptr, "mp4", path.c_str()), path,
        "opening an MP4 muxer");
  const AVCodec* h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!h264) throw Error(path.string() + ": this FFmpeg has no H.264 encoder (libx264)");
  w.stream = avformat_new_stream(w.format, nullptr);
  w.codec = avcodec_alloc_context3(h264);
  if (!w.stream || !w.codec) throw Error(path.string() + ": out of memory opening the encoder");
  // the encoder: yuv420p for every player, one thread (the cores belong to training), crf 23
  w.codec->width = width;
  w.codec->height = height;
  w.codec->time_base = AVRational{1, fps};
  w.codec->framerate = AVRational{fps, 1};
  w.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  w.codec->gop_size = 2 * fps;
  w.codec->thread_count = 1;
  if (w.format->oformat->flags & AVFMT_GLOBALHEADER) w.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(w.codec->priv_data, "preset", "veryfast", 0);
  av_opt_set(w.codec->priv_data, "crf", "23", 0);
  Check(avcodec_open2(w.codec, h264, nullptr), path, "opening the H.264 encoder");
  Check(avcodec_parameters_from_context(w.stream->codecpar, w.codec), path, "setting the stream");
  w.stream->time_base = w.codec->time_base;
  w.stream->avg_frame_rate = w.codec->framerate;
  // the RGB -> YUV converter and the reused frame and packet
  w.convert = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                             SWS_BILINEAR, nullptr, nullptr, nullptr);
  w.yuv = av_frame_alloc();
  w.packet = av_packet_alloc();
  if (!w.convert || !w.yuv || !w.packet) throw Error(path.string() + ": out of memory");
  w.yuv->format = AV_PIX_FMT_YUV420P;
  w.yuv->width = width;
  w.yuv->height = height;
  Check(av_frame_get_buffer(w.yuv, 0), path, "allocating a frame");
  // the file
  Check(avio_open(&w.format->pb, path.c_str(), AVIO_FLAG_WRITE), path, "opening the file");
  Check(avformat_write_header(w.format, nullptr), path, "writing the MP4 header");
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::Add(const Frame& frame) {
  Impl& w = *impl_;
  if (frame.width != w.width || frame.height != w.height) {
    throw Error(w.path.string() + ": frame of " + std::to_string(frame.width) + "x" +
                std::to_string(frame.height) + ", expected " + std::to_string(w.width) + "x" +
                std::to_string(w.height));
  }
  Check(av_frame_make_writable(w.yuv), w.path, "reusing a frame");
  const uint8_t* planes[1] = {frame.rgb.data()};
  const int strides[1] = {3 * frame.width};
  sws_scale(w.convert, planes, strides, 0, frame.height, w.yuv->data, w.yuv->linesize);
  w.yuv->pts = w.frames++;
  w.Encode(w.yuv);
}

void VideoWriter::Finish() {
  Impl& w = *impl_;
  w.Encode(nullptr);
  Check(av_write_trailer(w.format), w.path, "writing the MP4 index");
  Check(avio_closep(&w.format->pb), w.path, "closing the file");
}

int VideoWriter::Frames() const { return impl_->frames; }

VideoInfo ReadVideoInfo(const std::filesystem::path& path) {
  QuietLogs();
  // the container and its first video stream
  AVFormatContext* format = nullptr;
  Check(avformat_open_input(&format, path.c_str(), nullptr, nullptr), path, "opening the video");
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> format_owner(
      format, [](AVFormatContext* f) { avformat_close_input(&f); });
  Check(avformat_find_stream_info(format, nullptr), path, "reading the stream info");
  const AVCodec* decoder = nullptr;
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  Check(index, path, "finding a video stream");
  // its decoder
  std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> codec(
      avcodec_alloc_context3(decoder), [](AVCodecContext* c) { avcodec_free_context(&c); });
  Check(avcodec_parameters_to_context(codec.get(), format->streams[index]->codecpar), path,
        "reading the codec parameters");
  Check(avcodec_open2(codec.get(), decoder, nullptr), path, "opening the decoder");
  std::unique_ptr<AVPacket, void (*)(AVPacket*)> packet(av_packet_alloc(),
                                                        [](AVPacket* p) { av_packet_free(&p); });
  std::unique_ptr<AVFrame, void (*)(AVFrame*)> frame(av_frame_alloc(),
                                                     [](AVFrame* f) { av_frame_free(&f); });
  VideoInfo info;
  info.codec = decoder->name;
  info.fps = av_q2d(format->streams[index]->avg_frame_rate);
  // every packet decoded, then the decoder drained; the first frame kept as RGB
  auto drain = [&] {
    while (avcodec_receive_frame(codec.get(), frame.get()) >= 0) {
      info.width = frame->width;
      info.height = frame->height;
      if (info.frames++ == 0) info.first = ToRgb(*frame, path);
    }
  };
  while (av_read_frame(format, packet.get()) >= 0) {
    if (packet->stream_index == index) {
      Check(avcodec_send_packet(codec.get(), packet.get()), path, "decoding a frame");
      drain();
    }
    av_packet_unref(packet.get());
  }
  Check(avcodec_send_packet(codec.get(), nullptr), path, "flushing the decoder");
  drain();
  return info;
}

}  // namespace cfgail::viz
