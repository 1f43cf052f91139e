{
 "format": "subcert-certificate/1",
 "inputs": [
  {
   "path": "proofs/literature/dyn-levin-gregory-4point-family.toml",
   "sha256": "5137b89d03faa339c7c569523106cf9d15293e909c48427f782b488c46aa5a96"
  }
 ],
 "steps": [
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "kind": "family_divides",
   "m": 2,
   "n": 2
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "kind": "not_divides",
   "m": 2,
   "n": 3,
   "note": "sigma_2^3 does not divide a(z) at this point, so not identically",
   "point": {
    "w": "1/3"
   },
   "quotient": [
    "11/6",
    "-7/6",
    "1",
    "-1/3"
   ],
   "remainder": [
    "-13/6",
    "-13/3",
    "-13/6"
   ]
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "kind": "family_value",
   "m": 2,
   "quantity": "mask_at_one",
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": [
     [
      "2",
      [
       0
      ]
     ]
    ]
   }
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "kind": "family_value",
   "m": 2,
   "quantity": "sum_rule",
   "residue": 0,
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": [
     [
      "1",
      [
       0
      ]
     ]
    ]
   }
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "kind": "family_value",
   "m": 2,
   "quantity": "sum_rule",
   "residue": 1,
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": [
     [
      "1",
      [
       0
      ]
     ]
    ]
   }
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "kind": "family_value",
   "m": 2,
   "quantity": "tau",
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": []
   }
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "k": 0,
   "kind": "family_value",
   "m": 2,
   "quantity": "derivative_at_one",
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": [
     [
      "2",
      [
       0
      ]
     ]
    ]
   }
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "k": 1,
   "kind": "family_value",
   "m": 2,
   "quantity": "derivative_at_one",
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": []
   }
  },
  {
   "family": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerators": [
     [
      [
       "-1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [
      [
       "1",
       [
        0
       ]
      ]
     ],
     [
      [
       "1/2",
       [
        0
       ]
      ],
      [
       "1",
       [
        1
       ]
      ]
     ],
     [],
     [
      [
       "-1",
       [
        1
       ]
      ]
     ]
    ],
    "vars": [
     "w"
    ]
   },
   "k": 2,
   "kind": "family_value",
   "m": 2,
   "quantity": "derivative_at_one",
   "shift": -3,
   "value": {
    "denominator": [
     [
      "1",
      [
       0
      ]
     ]
    ],
    "numerator": [
     [
      "1",
      [
       0
      ]
     ],
     [
      "-16",
      [
       1
      ]
     ]
    ]
   }
  }
 ],
 "subject": {
  "id": "Dyn-Levin-Gregory 4-point interpolatory family (binary, tension w)",
  "kind": "analysis",
  "statement": "Dyn-Levin-Gregory 4-point interpolatory family (binary, tension w) (2-ary): sigma_2^2 divides a(z) identically and sigma_2^3 does not (generation degree 1, generically); identically in w: a(1) = 2, the sub-symbol sums (sum rules hold), tau = 0; a^(0)(1) = 2; a^(1)(1) = 0; a^(2)(1) = -(16*w - 1) (reproduction degree 1 generically); norms of the family are not certified",
  "verdict": "holds"
 },
 "tool": {
  "python": "3.11.7",
  "python-flint": "0.9.0",
  "subcert": "0.1.0"
 }
}
