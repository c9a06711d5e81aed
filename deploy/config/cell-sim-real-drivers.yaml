# The simulated cell through the real drivers: cell-sim speaks as a DENSO controller in
# b-CAP slave mode (the arm) and as an ATI Net F/T (the sensor) on the loopback, and
# cell-motion and cell-sensor run their `bcap` and `netft` drivers against it
# (docs/drivers.md). The arm's state then comes every 8 ms, the controller's cycle, instead
# of every tick. Everything else as cell-sim.yaml.
base: cell-sim.yaml

sim:
  arm_interface: bcap                # sim: topics cell/sim/joint_*; bcap: a b-CAP controller
  sensor_interface: netft            # sim: topic cell/sim/ft_raw; netft: an RDT stream
  bcap:
    address: 127.0.0.1
    port: 5007                       # RC8's b-CAP port
    transport: tcp                   # tcp or udp (as motion.bcap.transport)
    cycle: 0.008                     # [s] the slave mode's cycle, as an RC8's
    watchdog: 0.2                    # [s] no slvMove for this long in slave mode: left, arm held
  netft:
    address: 127.0.0.1
    port: 49152                      # RDT's port
    counts_per_force: 1000000        # [counts/N]
    counts_per_torque: 1000000       # [counts/(N*m)]
    calibration_port: 49151          # TCP: the calibration interface (READCALINFO)

sensor:
  driver: netft
  netft:
    address: 127.0.0.1
    port: 49152
    calibration_port: 49151          # the counts per unit are read from the sensor there
    first_record_timeout: 10.0       # [s] cell-sim may still be loading its scene

motion:
  driver: bcap
  bcap:
    address: 127.0.0.1
    port: 5007
    transport: tcp                   # tcp, or udp: datagrams, set-up requests retried (udp_retries)
    cycle: 0.008                     # [s] the controller's
    # a simulated cell's deadlines are loose (see cell-sim.yaml's motion section: a loaded
    # shared VM stalls every process for tens of ms, 108 ms seen); on a real controller a few
    # ms: the reply is due within the cycle
    reply_margin: 0.25               # [s]
    setup_timeout: 10.0              # [s] each set-up request, and the connection (cell-sim starting)
