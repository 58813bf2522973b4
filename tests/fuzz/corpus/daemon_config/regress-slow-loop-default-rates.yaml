realtime: {period_s: 2.1e-3}
