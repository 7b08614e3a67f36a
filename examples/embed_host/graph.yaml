# The graph the embed_host example loads in its second form: a counting source doubled by a
# pass-through; embed_host prints every packet of double.out.
saccade: 1
name: embed_example
nodes:
  count:
    plugin: test.graph.counter
    params: {count: 3, rate_hz: 10}
  double:
    plugin: test.graph.passthrough
    params: {gain: 2}
    inputs: {in: count.value}
