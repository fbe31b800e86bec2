"""``python -m homeskills_rosbridge.standin``: serve the stand-in until Ctrl-C."""
import argparse
import time

from homeskills_rosbridge.standin import StandInRobot, StandInServer


def main() -> None:
    p = argparse.ArgumentParser(prog="python -m homeskills_rosbridge.standin",
                                description="A stand-in rosbridge v2 server with a simulated "
                                            "robot (not ROS): for trying the adapter.")
    p.add_argument("--port", type=int, default=9090)
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--wall-x", type=float, default=0.80,
                   help="distance of the wall ahead of the base (m, default 0.80)")
    p.add_argument("--switch", type=float, nargs=2, metavar=("Y", "Z"), default=None,
                   help="put a rocker switch on the wall at base-frame (y, z)")
    p.add_argument("--image-size", default="64x48", metavar="WxH")
    args = p.parse_args()
    w, h = (int(v) for v in args.image_size.lower().split("x"))
    model = StandInRobot(wall_x=args.wall_x, switch=args.switch, image_size=(w, h))
    with StandInServer(args.port, host=args.host, model=model) as server:
        print(f"rosbridge stand-in on ws://{args.host}:{server.port} (Ctrl-C stops it)",
              flush=True)
        try:
            while True:
                time.sleep(1)
        except KeyboardInterrupt:
            pass


if __name__ == "__main__":
    main()
