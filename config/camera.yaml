# pole_quad/CameraDriverNodelet parameters for the vehicle's camera (the paper's PS3 Eye,
# 320x240 at 100 Hz). Loaded into the nodelet's private namespace by launch/camera.launch.
# Reconfigurable at run time (cfg/CameraDriver.cfg): mode/rate/source changes restart
# streaming; exposure, gain and white balance are applied live.
source: v4l2                 # v4l2 (live) or file (recorded footage, see camera_file.launch)
device: /dev/video0          # prefer /dev/v4l/by-id/usb-...-video-index0: stable across replugs
width: 320                   # [px]
height: 240                  # [px]
frame_rate: 100.0            # [Hz]
pixel_format: auto           # auto (GREY if offered, else YUYV), yuyv or grey
buffer_count: 4              # mmap streaming buffers [-]
# Fixed exposure and gain: auto exposure shifts brightness under the line tracker.
auto_exposure: false
exposure: 80                 # device units (PS3 Eye: 0-255; UVC: 100 us, 80 = 8 ms < 10 ms period)
auto_gain: false
gain: 20                     # device units
auto_white_balance: false
white_balance_temperature: 4600  # [K], where the device has the control
# Not reconfigurable:
frame_id: camera_optical
camera_name: ps3eye
camera_info_url: package://pole_quad/config/camera_ps3eye_320x240.yaml
reconnect_period: 1.0        # [s] between attempts to reopen a lost or absent camera
grab_timeout: 0.2            # [s] wait for one frame before counting a timeout
