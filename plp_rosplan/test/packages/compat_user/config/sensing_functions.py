# Sensing functions, named after the predicates they sense.


def light_on(res, params):
    # the lights service names the waypoints whose light is on: "wp1 wp2"
    lit = res.message.split()
    return [(wp, wp in lit) for wp in params[0]]
